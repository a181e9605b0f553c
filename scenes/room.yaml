# A room: four walls, a table and a drone that takes off from the floor, crosses the room and
# lands on the table. Its downward range finder reads the height over the floor, then over the
# table top (ranges.csv); its lidar scans the room (lidar/lander.scan/*.pcd, points in the
# sensor frame); its IMU reads specific force and rates with the BMI088-like noise (imu.csv).
name: room
duration: 12.0
world: {physics_hz: 1000, log_hz: 100}
obstacles:
  - {name: wall_n, shape: box, size: [8.4, 0.2, 2.8], position: [0, 3.1, 1.4], color: [0.85, 0.83, 0.78]}
  - {name: wall_s, shape: box, size: [8.4, 0.2, 2.8], position: [0, -3.1, 1.4], color: [0.85, 0.83, 0.78]}
  - {name: wall_e, shape: box, size: [0.2, 6.0, 2.8], position: [4.1, 0, 1.4], color: [0.8, 0.78, 0.74]}
  - {name: wall_w, shape: box, size: [0.2, 6.0, 2.8], position: [-4.1, 0, 1.4], color: [0.8, 0.78, 0.74]}
  - {name: table, shape: box, size: [1.6, 0.9, 0.05], position: [2, 1, 0.725], color: [0.55, 0.38, 0.22]}
  - {name: leg, shape: cylinder, radius: 0.04, height: 0.7, count: 4, layout: points,
     points: [[1.3, 0.6, 0], [2.7, 0.6, 0], [1.3, 1.4, 0], [2.7, 1.4, 0]], color: [0.4, 0.28, 0.16]}
  - {name: lamp, shape: sphere, radius: 0.25, position: [-3, -2.2, 0.25], color: [0.95, 0.9, 0.6]}
drones:
  - name: lander
    model: crazyflie
    position: [-2.5, -1.5, 0.015]
    color: [0.2, 0.5, 0.9]
    sensors:
      - {type: range, name: down, direction: [0, 0, -1], max_range: 4, rate_hz: 50, noise_std: 0.002}
      - {type: lidar, name: scan, channels: 16, points_per_channel: 360, vertical_fov_deg: [-15, 15], max_range: 20, rate_hz: 5}
      - {type: imu, name: imu, rate_hz: 500, accel_noise_density: 2.0e-3, accel_random_walk: 3.0e-3,
         gyro_noise_density: 1.7e-4, gyro_random_walk: 2.0e-5}
events:
  - {t: 0.5, drone: lander, target: [-2.5, -1.5, 1.2]}
  - {t: 2.5, drone: lander, target: [2, 1, 1.2]}
  - {t: 7.0, drone: lander, target: [2, 1, 0.8]}
  - {t: 9.0, drone: lander, target: [2, 1, 0.76]}
camera: {mode: fixed, position: [-3.6, -2.8, 2.6], look_at: [1, 0.5, 0.6], fov_deg: 70}
