# A forest: 60 poles at random (seed 4, at least 1.5 m apart) and a Crazyflie flying a
# minimum-snap path through it at 1.5 m/s, its waypoints (every metre) planned around the poles with 0.8 m of
# clearance (A* on a 0.25 m grid, then cut to the points in sight of each other; the poles'
# positions from Simulation.obstacles()). It carries a 16-channel lidar (lidar/flyer.scan/*.pcd)
# and a downward range finder (ranges.csv). summary.json: obstacle_collisions 0.
name: forest
duration: 20.0
world: {physics_hz: 1000, log_hz: 100}
obstacles:
  - {name: tree, shape: cylinder, radius: 0.15, height: 5, count: 60, layout: random,
     box: {min: [-10, -10, 0], max: [10, 10, 0]}, spacing: 1.5, seed: 4, color: [0.45, 0.33, 0.22]}
drones:
  - name: flyer
    model: crazyflie
    position: [-12, 0, 1.5]
    color: [0.9, 0.3, 0.2]
    trajectory:
      type: path
      waypoints: [[-12, 0, 1.5], [-11, 0, 1.5], [-10, 0, 1.5], [-9, 0, 1.5], [-8, 0, 1.5], [-7, 0, 1.5], [-6, 0, 1.5], [-5, 0, 1.5], [-4.25, 0.75, 1.5], [-3.5, 1.5, 1.5], [-2.45, 1.4, 1.5], [-1.4, 1.3, 1.5], [-0.35, 1.2, 1.5], [0.7, 1.1, 1.5], [1.75, 1, 1.5], [2.25, 0.75, 1.5], [3.21875, 0.78125, 1.5], [4.1875, 0.8125, 1.5], [5.15625, 0.84375, 1.5], [6.125, 0.875, 1.5], [7.09375, 0.90625, 1.5], [8.0625, 0.9375, 1.5], [9.03125, 0.96875, 1.5], [10, 1, 1.5], [11, 0.5, 1.5], [12, 0, 1.5]]
      times: [0.00, 1.67, 2.33, 3.00, 3.67, 4.33, 5.00, 5.67, 6.37, 7.08, 7.78, 8.49, 9.19, 9.89, 10.60, 10.97, 11.62, 12.26, 12.91, 13.55, 14.20, 14.85, 15.49, 16.14, 16.88, 18.63]
    sensors:
      - {type: range, name: down, direction: [0, 0, -1], max_range: 8, rate_hz: 50}
      - {type: lidar, name: scan, channels: 16, points_per_channel: 360, vertical_fov_deg: [-15, 15], max_range: 20, rate_hz: 10}
camera: {mode: fixed, position: [-15, -14, 11], look_at: [0, 0, 0.5], fov_deg: 55, trails: true, trail_seconds: 10}
