# 1e5 drones for one tick: loading and tearing down are linear (teardown removed each body from
# Bullet's object array by a linear search: 460 s). Reliability.AHundredThousandDronesExitPromptly.
name: grid_100k
duration: 0.001
world: {physics_hz: 1000}
groups:
  - {name: g, count: 100000, model: crazyflie, layout: grid, spacing: 1.0, altitude: 2}
