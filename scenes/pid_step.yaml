# Lesson: the PID step response. A seed_quad hovers at z = 0 (no ground in this scene) and its
# altitude reference steps to 1 m at t = 1 s. summary.json reports overshoot, rise time, 2 %
# settling time and steady-state error.
name: pid_step
duration: 8.0
world: {physics_hz: 1000, gravity: 9.81, ground: false, log_hz: 100}
drones:
  - name: d0
    model: seed_quad
    position: [0, 0, 0]
    controller: {type: cascaded}
events:
  - {t: 1.0, drone: d0, target: [0, 0, 1]}
camera: {mode: fixed, position: [-4, 0, 0.5], look_at: [0, 0, 0.5]}
