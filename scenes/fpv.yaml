# An onboard camera on the gate course: a Crazyflie carries a forward camera (RGB,
# depth, segmentation, 96x72 at 30 Hz) and the Crazyflie's own IMU (its BMI088, taken from the
# model file by name), and flies the minimum-snap path of gates.yaml 1.5 s behind another, so
# its camera sees a drone as well as the gates. In `dronesim gui` the first
# drone starts selected and its camera shows in the inset (RGB / depth / segmentation on the
# inset; hover for the depth or the id under the cursor). `dronesim run scenes/fpv.yaml
# --sensors` writes every frame to DIR/cameras/, the IMU to DIR/imu.csv.
name: fpv
duration: 14.0
world: {physics_hz: 1000, log_hz: 100}
obstacles:
  - {name: gate1, shape: mesh, file: assets/meshes/gate.obj, position: [4, 0, 1.5], color: [0.95, 0.45, 0.1]}
  - {name: gate2, shape: mesh, file: assets/meshes/gate.obj, position: [8, 4, 1.5], rpy: [0, 0, 1.5708], color: [0.95, 0.45, 0.1]}
  - {name: gate3, shape: mesh, file: assets/meshes/gate.obj, position: [4, 8, 1.5], color: [0.95, 0.45, 0.1]}
  - {name: gate4, shape: mesh, file: assets/meshes/gate.obj, position: [0, 4, 1.5], rpy: [0, 0, 1.5708], color: [0.95, 0.45, 0.1]}
drones:
  - name: pilot
    model: crazyflie
    position: [-2.5, 0, 1.5]
    color: [0.9, 0.3, 0.2]
    trajectory: {type: path, waypoints: [[-2.5, 0, 1.5], [4, 0, 1.5], [8, 4, 1.5], [4, 8, 1.5], [0, 4, 1.5], [1, 1, 1.0]],
                 times: [0, 4.5, 7.0, 9.5, 12.0, 14.0]}
    sensors:
      - {type: camera, name: fpv, size: [96, 72], fov_deg: 90, rate_hz: 30, position: [0.03, 0, 0.01],
         rpy: [0, 0, 0], channels: [rgb, depth, segmentation], near: 0.02, far: 50}
      - imu
  - name: second
    model: crazyflie
    position: [-1, 0, 1.5]
    color: [0.2, 0.5, 0.9]
    trajectory: {type: path, waypoints: [[-1, 0, 1.5], [4, 0, 1.5], [8, 4, 1.5], [4, 8, 1.5], [0, 4, 1.5], [1, 1, 1.5]],
                 times: [0, 3.0, 5.5, 8.0, 10.5, 12.5]}
camera: {mode: fixed, position: [-5, -6, 6], look_at: [4, 4, 1], trails: true, trail_seconds: 4}
