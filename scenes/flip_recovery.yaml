# Lesson: recovery from nearly upside down (Lee, Leok, McClamroch 2010, second example).
# Both seed_quads start pitched 178 deg (nearly upside down), 12 m up, told to hold their
# position. The geometric SO(3) controller turns them upright. The naive Euler-angle PD reads
# this attitude as roll = 180 deg, pitch = 2 deg, yaw = 180 deg and fights all three at once;
# while inverted its pitch and yaw loops have the wrong sign (body rates are not Euler rates),
# and it takes longer. (About the roll axis the Euler PD is the quicker one: its error grows
# with the angle, while Lee's e_R = sin(angle) is weak near 180 deg. README has both.)
name: flip_recovery
duration: 8.0
world: {physics_hz: 1000, gravity: 9.81, ground: true, log_hz: 100}
drones:
  # q = (cos 89 deg, 0, sin 89 deg, 0): 178 deg about body y
  - name: geometric
    model: seed_quad
    position: [0, -1.5, 12]
    orientation: [0.0174524, 0.0, 0.9998477, 0.0]
    controller: {type: cascaded, attitude: geometric}
    color: [0.2, 0.7, 0.3]
  - name: euler
    model: seed_quad
    position: [0, 1.5, 12]
    orientation: [0.0174524, 0.0, 0.9998477, 0.0]
    controller: {type: cascaded, attitude: euler}
    color: [0.85, 0.25, 0.2]
camera: {mode: fixed, position: [-3.8, 0, 11.8], look_at: [0, 0, 10.9], fov_deg: 50}
