# A gate course: three Crazyflies fly a minimum-snap path through four racing gates
# (assets/meshes/gate.obj, a 1.2 m opening), 1.5 s apart. summary.json: obstacle_collisions
# per drone (0 when the path clears every bar) and the tracking error along the path.
name: gates
duration: 16.0
world: {physics_hz: 1000, log_hz: 100}
obstacles:
  - {name: gate1, shape: mesh, file: assets/meshes/gate.obj, position: [4, 0, 1.5], color: [0.95, 0.45, 0.1]}
  - {name: gate2, shape: mesh, file: assets/meshes/gate.obj, position: [8, 4, 1.5], rpy: [0, 0, 1.5708], color: [0.95, 0.45, 0.1]}
  - {name: gate3, shape: mesh, file: assets/meshes/gate.obj, position: [4, 8, 1.5], color: [0.95, 0.45, 0.1]}
  - {name: gate4, shape: mesh, file: assets/meshes/gate.obj, position: [0, 4, 1.5], rpy: [0, 0, 1.5708], color: [0.95, 0.45, 0.1]}
drones:
  - name: first
    model: crazyflie
    position: [-1, 0, 1.5]
    color: [0.9, 0.3, 0.2]
    trajectory: {type: path, waypoints: [[-1, 0, 1.5], [4, 0, 1.5], [8, 4, 1.5], [4, 8, 1.5], [0, 4, 1.5], [1, 1, 1.5]],
                 times: [0, 3.0, 5.5, 8.0, 10.5, 12.5]}
  - name: second
    model: crazyflie
    position: [-2.5, 0, 1.5]
    color: [0.2, 0.5, 0.9]
    trajectory: {type: path, waypoints: [[-2.5, 0, 1.5], [4, 0, 1.5], [8, 4, 1.5], [4, 8, 1.5], [0, 4, 1.5], [1, 1, 1.0]],
                 times: [0, 4.5, 7.0, 9.5, 12.0, 14.0]}
  - name: third
    model: crazyflie
    position: [-4, 0, 1.5]
    color: [0.3, 0.75, 0.3]
    trajectory: {type: path, waypoints: [[-4, 0, 1.5], [4, 0, 1.5], [8, 4, 1.5], [4, 8, 1.5], [0, 4, 1.5], [1, 1, 2.0]],
                 times: [0, 6.0, 8.5, 11.0, 13.5, 15.5]}
camera: {mode: fixed, position: [-5, -6, 6], look_at: [4, 4, 1], trails: true, trail_seconds: 6}
