# Golden: every obstacle shape with its shadow: a box wall turned 0.3 rad, a pole (cylinder), a
# ball (sphere) and the gate mesh, with a seed_quad hovering in front of the gate.
name: render_obstacles
duration: 0.1
world: {physics_hz: 1000, ground: true}
drones:
  - {name: d0, model: seed_quad, position: [0, 0, 1.5], color: [0.9, 0.3, 0.2]}
obstacles:
  - {name: wall, shape: box, size: [0.2, 4, 2.5], position: [4, 1.5, 1.25], rpy: [0, 0, 0.3], color: [0.8, 0.78, 0.74]}
  - {name: pole, shape: cylinder, radius: 0.12, height: 3, position: [2, -2, 1.5], color: [0.45, 0.33, 0.22]}
  - {name: ball, shape: sphere, radius: 0.4, position: [-1, -1.5, 0.4], color: [0.3, 0.6, 0.9]}
  - {name: gate, shape: mesh, file: ../../assets/meshes/gate.obj, position: [1.5, 0, 1.5], color: [0.95, 0.45, 0.1]}
camera: {mode: fixed, position: [-4, -5, 3.5], look_at: [1.5, 0, 1.2], fov_deg: 55}
