# Lesson: open loop vs closed loop. Two seed_quads hover at 2 m; at t = 2 s both get the same
# sideways push. The open-loop one (hover feed-forward only) drifts away; the closed-loop one
# (cascaded PID + geometric attitude) returns to its setpoint.
name: open_vs_closed_loop
duration: 8.0
world: {physics_hz: 1000, gravity: 9.81, ground: true, log_hz: 100}
drones:
  - name: open
    model: seed_quad
    position: [0, -1, 2]
    controller: {type: open_loop}
    color: [0.85, 0.25, 0.2]
  - name: closed
    model: seed_quad
    position: [0, 1, 2]
    controller: {type: cascaded}
    color: [0.2, 0.7, 0.3]
events:
  - {t: 2.0, drone: open, push: {force: [3, 0, 0], duration: 0.3}}
  - {t: 2.0, drone: closed, push: {force: [3, 0, 0], duration: 0.3}}
camera: {mode: fixed, position: [2, -7, 3], look_at: [2, 0, 2]}
