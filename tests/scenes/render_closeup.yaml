# Golden: close-up of a hovering seed_quad: propellers (two dark, two light: the two spin
# directions), motor pods, the hub, and the orange target star just above it.
name: render_closeup
duration: 0.1
world: {physics_hz: 1000, ground: true}
drones:
  - {name: d0, model: seed_quad, position: [0, 0, 1.0], target: [0.0, 0.0, 1.35], rpy: [0, 0, 0.3], color: [0.9, 0.3, 0.2]}
camera: {mode: fixed, position: [0.55, -0.75, 1.55], look_at: [0, 0, 1.05], fov_deg: 55}
