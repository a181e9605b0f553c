# A URDF model flies: gym-pybullet-drones' cf2x (assets/drones/cf2x.urdf, read through
# urdfdom) beside dronesim's own Crazyflie (assets/drones/crazyflie.yaml), both taking off from
# the ground and flying the same 1 m box at 240 Hz physics, gym-pybullet-drones' default. The
# URDF carries no controller: its gains are the Crazyflie's scaled per unit mass and inertia
# (drones/urdf.hpp). Its motors have no lag (gym-pybullet-drones applies the RPM at once), so it
# tracks a little tighter than the Crazyflie with its 72 ms motors.
name: urdf_cf2x
duration: 10.0
world: {physics_hz: 240, log_hz: 48}
drones:
  - {name: cf2x_urdf, model: cf2x, position: [0, 0, 0.02], target: [0, 0, 1], color: [0.2, 0.5, 0.9],
     controller: {rate_hz: 240, position_rate_hz: 48}}
  - {name: crazyflie_yaml, model: crazyflie, position: [0, 1, 0.02], target: [0, 1, 1], color: [0.9, 0.4, 0.2],
     controller: {rate_hz: 240, position_rate_hz: 48}}
events:
  - {t: 3.0, drone: cf2x_urdf, target: [1, 0, 1]}
  - {t: 3.0, drone: crazyflie_yaml, target: [1, 1, 1]}
  - {t: 5.0, drone: cf2x_urdf, target: [1, 0, 2]}
  - {t: 5.0, drone: crazyflie_yaml, target: [1, 1, 2]}
  - {t: 7.0, drone: cf2x_urdf, target: [0, 0, 1]}
  - {t: 7.0, drone: crazyflie_yaml, target: [0, 1, 1]}
camera: {mode: fixed, position: [-3, -3, 2.5], look_at: [0.5, 0.5, 1]}
