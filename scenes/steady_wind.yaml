# Lesson: a steady breeze. 4 m/s of wind along +x pushes each seed_quad with its drag
# (0.1 N/(m/s) x 4 m/s = 0.4 N). PD (no I term) settles with an offset of about
# disturbance / K_p = 0.4 / 6 = 6.7 cm; PID integrates the offset away.
name: steady_wind
duration: 25.0
world: {physics_hz: 1000, gravity: 9.81, ground: true, log_hz: 100, wind: {velocity: [4, 0, 0]}}
drones:
  - name: pd
    model: seed_quad
    position: [0, -1, 2]
    controller: {type: cascaded, gains: {ki: [0, 0, 0]}}
    color: [0.85, 0.25, 0.2]
  - name: pid
    model: seed_quad
    position: [0, 1, 2]
    controller: {type: cascaded}
    color: [0.2, 0.7, 0.3]
camera: {mode: fixed, position: [0, -6, 2.5], look_at: [0, 0, 2]}
