# Lesson: gust rejection. A seed_quad hovers at 2 m; a gust (a push of 10 N for 0.25 s) carries it
# about 0.5 m sideways (+y, to its left); the cascaded controller brings it back.
name: gust_rejection
duration: 8.0
world: {physics_hz: 1000, gravity: 9.81, ground: true, log_hz: 100}
drones:
  - name: d0
    model: seed_quad
    position: [0, 0, 2]
    controller: {type: cascaded}
events:
  - {t: 1.0, drone: d0, push: {force: [0, 10, 0], duration: 0.25}}
camera: {mode: fixed, position: [-5, 0.3, 2.5], look_at: [0, 0.3, 2]}
