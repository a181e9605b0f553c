# Golden: one seed_quad hovering at 1.2 m, seen from the side.
name: render_hover_side
duration: 0.5
world: {physics_hz: 1000, ground: true}
drones:
  - {name: d0, model: seed_quad, position: [0, 0, 1.2], color: [0.9, 0.3, 0.2]}
camera: {mode: fixed, position: [0.25, -1.35, 1.4], look_at: [0, 0, 1.0], fov_deg: 45, targets: false}
