# seed_quad: the lecture's worked example (MIT 16.485, Carlone, lectures 6-7), "+" layout.
# Source: ../shared/reference/quadrotor-control-lesson.txt for m, c_f, c_d, L; the lesson gives
# no inertia, motor lag, speed limits, drag or size, so those are our choices (marked CHOSEN).
name: seed_quad
source: "lecture worked example; CHOSEN values noted per field"
mass: 1.0                      # kg (lesson)
inertia: [0.01, 0.01, 0.018]   # Ixx, Iyy, Izz, kg*m^2 (CHOSEN: order 1e-2 for a 1 kg, 0.25 m quad)
# Rotor positions in the body frame (FLU, m) and reaction-torque spin signs s_i. With arm L = 0.25 m
# this layout makes the derived mixer equal the lesson's Fbar: rotor 1 at (-L,0), 2 at (0,-L),
# 3 at (L,0), 4 at (0,L); yaw row [-c_d, c_d, -c_d, c_d].
rotors:
  - {position: [-0.25, 0.0, 0.0], spin: -1}
  - {position: [0.0, -0.25, 0.0], spin: 1}
  - {position: [0.25, 0.0, 0.0], spin: -1}
  - {position: [0.0, 0.25, 0.0], spin: 1}
c_f: 1.0e-5          # thrust coefficient, N/(rad/s)^2 (lesson)
c_d: 1.0e-6          # reaction-torque coefficient, N*m/(rad/s)^2 (lesson)
motor_tau: 0.02      # motor time constant, s (CHOSEN: typical of 10-inch props)
w_min: 0.0           # rad/s (CHOSEN: rotors do not reverse)
w_max: 800.0         # rad/s (CHOSEN: 6.4 N per rotor, thrust-to-weight 2.6)
drag:
  linear: [0.1, 0.1, 0.1]   # body-axis drag, N/(m/s) (CHOSEN: the lesson's altitude-axis b = 0.1)
  rotor: [0.0, 0.0, 0.0]    # N/((rad/s)*(m/s))
collision:
  half_extents: [0.3, 0.3, 0.05]   # m (CHOSEN: arm plus part of the prop disc)
prop_radius: 0.1     # m (CHOSEN): rendering and ground effect (on: the file gives prop_radius)
# Rotor + propeller inertia about the spin axis, J_r. The lesson gives none; this is the published
# value of a quadrotor of the same class: the EPFL OS4 (0.65 kg, arm 0.23 m, 0.15 m props), S.
# Bouabdallah and R. Siegwart, "Backstepping and sliding-mode techniques applied to an indoor micro
# quadrotor", ICRA 2005, Table I: J_r = 6e-5 kg*m^2. (Our own estimate from an 8-inch, 10 g prop
# and a 20 g motor bell was 3.7e-5, the same order.)
rotor_inertia: 6.0e-5   # kg*m^2
# Default controller. Gains found by pole placement on the linearised loops and then checked in
# the lesson scenes (README, "Controllers"): attitude wn = 15 rad/s, zeta = 0.8 (k_R = J wn^2,
# k_w = 2 zeta wn J); yaw wn = 8 rad/s; position wn ~ 2.4 rad/s, zeta ~ 0.8 (kp = m wn^2, kd = 2 zeta wn m).
controller:
  type: cascaded
  rate_hz: 500            # attitude loop, Hz
  position_rate_hz: 250   # position loop, Hz
  attitude: geometric
  gains:
    kp: [12.0, 12.0, 12.0]    # N/m
    ki: [1.5, 1.5, 4.0]       # N/(m*s)
    kd: [6.0, 6.0, 6.0]       # N/(m/s)
    i_limit: 4.0              # N
    i_zone: 0.03              # m: the integrator sees the error clamped to 3 cm (no tail after a step)
    brake_accel: 5.0          # m/s^2: far targets approached no faster than 0.5 g can brake (8 m step: 0.1 % overshoot, was 17.7)
    tilt_limit: 0.6           # rad
    k_R: [2.25, 2.25, 1.15]   # N*m/rad
    k_w: [0.24, 0.24, 0.23]   # N*m/(rad/s)
  # Hover LQR weights by Bryson's rule (1 / acceptable deviation^2): 0.1 m, 0.5 m/s, 0.2 rad,
  # 1 rad/s; inputs 5 N of thrust change and 0.5 N*m of torque.
  lqr:
    q: [100, 100, 100, 4, 4, 4, 25, 25, 25, 1, 1, 1]
    r: [0.04, 4, 4, 4]
