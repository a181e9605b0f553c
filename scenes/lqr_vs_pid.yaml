# LQR versus cascaded PID: the same 1 m step (x and z) at t = 1 s for a hover-LQR seed_quad
# (weights from the model file, Bryson's rule) and a cascaded PID + geometric one.
name: lqr_vs_pid
duration: 8.0
world: {physics_hz: 1000, gravity: 9.81, ground: true, log_hz: 100}
drones:
  - name: lqr
    model: seed_quad
    position: [0, -1, 2]
    controller: {type: lqr, rate_hz: 500}
    color: [0.6, 0.3, 0.9]
  - name: pid
    model: seed_quad
    position: [0, 1, 2]
    controller: {type: cascaded}
    color: [0.2, 0.7, 0.3]
events:
  - {t: 1.0, drone: lqr, target: [1, -1, 3]}
  - {t: 1.0, drone: pid, target: [1, 1, 3]}
camera: {mode: fixed, position: [0.5, -7, 3.5], look_at: [0.5, 0, 2.5]}
