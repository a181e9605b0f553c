# Golden: a swarm of nine seed_quads seen from above, 0.3 s after each got a target 0.3 m to +x.
name: render_swarm_top
duration: 0.3
world: {physics_hz: 1000, ground: true}
drones:
  - {name: d0, model: seed_quad, position: [-1.5, -1.5, 1.2], target: [-1.2, -1.5, 1.2], color: [0.9, 0.3, 0.2]}
  - {name: d1, model: seed_quad, position: [-1.5, 0.0, 1.2], target: [-1.2, 0.0, 1.2], color: [0.2, 0.5, 0.9]}
  - {name: d2, model: seed_quad, position: [-1.5, 1.5, 1.2], target: [-1.2, 1.5, 1.2], color: [0.2, 0.7, 0.3]}
  - {name: d3, model: seed_quad, position: [0.0, -1.5, 1.2], target: [0.3, -1.5, 1.2], color: [0.9, 0.7, 0.1]}
  - {name: d4, model: seed_quad, position: [0.0, 0.0, 1.2], target: [0.3, 0.0, 1.2], color: [0.6, 0.3, 0.9]}
  - {name: d5, model: seed_quad, position: [0.0, 1.5, 1.2], target: [0.3, 1.5, 1.2], color: [0.1, 0.7, 0.7]}
  - {name: d6, model: seed_quad, position: [1.5, -1.5, 1.2], target: [1.8, -1.5, 1.2], color: [0.9, 0.4, 0.6]}
  - {name: d7, model: seed_quad, position: [1.5, 0.0, 1.2], target: [1.8, 0.0, 1.2], color: [0.5, 0.5, 0.5]}
  - {name: d8, model: seed_quad, position: [1.5, 1.5, 1.2], target: [1.8, 1.5, 1.2], color: [0.95, 0.55, 0.1]}
camera: {mode: fixed, position: [0, -0.6, 6.5], look_at: [0, 0, 0], fov_deg: 55}
