# Ground effect: two seed_quads descend from 1.5 m to hover 15 cm above the ground (10 cm of
# clearance under the frame). The left one feels the ground (Cheeseman-Bennett, on by default for
# a model with a prop radius); the right one has it switched off. Near the ground the left one
# needs about 1.4 % less rotor speed (thrust gain 1.029 at h = 1.5 R), and floats up a little as it
# arrives until its integrator has caught up (README, "Ground effect").
name: landing
duration: 10.0
world: {physics_hz: 1000, gravity: 9.81, ground: true, log_hz: 100}
drones:
  - {name: with_ground_effect, model: seed_quad, position: [0, 0, 1.5], color: [0.9, 0.3, 0.2]}
  - {name: without, model: seed_quad, position: [1.5, 0, 1.5], ground_effect: false, color: [0.2, 0.5, 0.9]}
events:
  - {t: 1.0, drone: with_ground_effect, target: [0, 0, 0.15]}
  - {t: 1.0, drone: without, target: [1.5, 0, 0.15]}
camera: {mode: fixed, position: [0.75, -3.5, 0.8], look_at: [0.75, 0, 0.4], fov_deg: 50}
