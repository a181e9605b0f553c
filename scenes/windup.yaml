# Lesson: integrator windup. Two seed_quads sit on the ground with a target 1 m up, held down
# (a 40 N downward push) for 6 s, then released. Both have a large integrator bound; one uses
# conditional integration (no integration while the output or the mixer saturates), the other
# integrates regardless and overshoots far more on release.
name: windup
duration: 14.0
world: {physics_hz: 1000, gravity: 9.81, ground: true, log_hz: 100}
drones:
  - name: anti_windup
    model: seed_quad
    position: [0, -1, 0.05]
    target: [0, -1, 1.05]
    controller: {type: cascaded, gains: {ki: [1.5, 1.5, 3.0], i_limit: 30, i_zone: 1000, anti_windup: true}}
    color: [0.2, 0.7, 0.3]
  - name: no_anti_windup
    model: seed_quad
    position: [0, 1, 0.05]
    target: [0, 1, 1.05]
    controller: {type: cascaded, gains: {ki: [1.5, 1.5, 3.0], i_limit: 30, i_zone: 1000, anti_windup: false}}
    color: [0.85, 0.25, 0.2]
events:
  - {t: 0.0, drone: anti_windup, push: {force: [0, 0, -40], duration: 6.0}}
  - {t: 0.0, drone: no_anti_windup, push: {force: [0, 0, -40], duration: 6.0}}
camera: {mode: fixed, position: [-6, 0, 2], look_at: [0, 0, 1]}
