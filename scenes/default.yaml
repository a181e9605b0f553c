# The default scene: two drones of different models hover, take a new target, and one gets pushed.
name: default
duration: 8.0
world: {physics_hz: 1000, gravity: 9.81, ground: true, log_hz: 100, wind: {velocity: [0.5, 0, 0]}}
drones:
  - name: seed
    model: seed_quad
    position: [0, 0, 1.5]
    target: [0, 0, 1.5]
    color: [0.9, 0.3, 0.2]
  - name: cf
    model: crazyflie
    position: [1, 0, 1.0]
    target: [1, 0, 1.0]
    color: [0.2, 0.5, 0.9]
events:
  - {t: 1.0, drone: seed, target: [0.5, 0.5, 2.0]}
  - {t: 1.0, drone: cf, target: [1.5, 0.5, 1.5]}
  - {t: 4.0, drone: seed, push: {force: [0, -4, 0], duration: 0.2}}
camera: {mode: fixed, position: [-3, -4, 3], look_at: [0.5, 0, 1.5]}
