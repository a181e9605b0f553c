# The interactive demo (`dronesim gui` opens it by default): four drones of two models in a
# gentle, gusty breeze. The first is selected; click the ground view to send it somewhere,
# shift-click to queue waypoints, drag the gains on the panel and watch the step response.
name: click_demo
duration: 30.0
world: {physics_hz: 1000, gravity: 9.81, ground: true, log_hz: 100,
        wind: {velocity: [0.6, 0.2, 0], turbulence: 0.15, turbulence_tau: 1.5}}
drones:
  - {name: seed, model: seed_quad, position: [0, 0, 1.5], color: [0.9, 0.3, 0.2]}
  - {name: cf1, model: crazyflie, position: [1.5, 0, 1.0], color: [0.2, 0.5, 0.9]}
  - {name: cf2, model: crazyflie, position: [0, 1.5, 1.0], color: [0.2, 0.75, 0.35]}
  - {name: lqr, model: seed_quad, position: [-1.5, 0, 1.5], color: [0.85, 0.7, 0.15],
     controller: {type: lqr}}
camera: {mode: fixed, position: [-4.5, -5.5, 4.0], look_at: [0, 0, 1.0], fov_deg: 55, trails: true}
