# crazyflie: Bitcraze Crazyflie 2.0, "x" layout. Mass and inertia from the system identification
# of J. Foerster, "System Identification of the Crazyflie 2.0 Nano Quadrocopter", BSc thesis,
# ETH Zurich IDSC, 2015 (also used by CrazyS and later Crazyflie models); rotor coefficients and
# limits from RotorPy (vehicles/crazyflie_params.py, rad/s units); drag from gym-pybullet-drones
# (assets/cf2x.urdf). Source: ../shared/reference/vehicle-parameters.md.
name: crazyflie
source: "Foerster 2015 (ETH) mass and inertia; RotorPy crazyflie_params.py rotors; drag from gym-pybullet-drones cf2x.urdf"
mass: 0.027                         # kg (Bitcraze take-off weight, the mass Foerster's inertia goes with)
# Foerster's diagonal, 1e-6 kg*m^2: 16.571710, 16.655602, 29.261652 (the products of inertia,
# 0.72-1.8e-6, are left out: the body axes are taken as principal). A rigid body: 16.57 + 16.66 >=
# 29.26. (RotorPy's 1.43e-5, 1.43e-5, 2.89e-5 are not: Izz > Ixx + Iyy.)
inertia: [1.657171e-5, 1.6655602e-5, 2.9261652e-5]  # Ixx, Iyy, Izz, kg*m^2
# Arm 0.043 m on the diagonals (RotorPy): +-0.043/sqrt(2) = +-0.0304 m on x and y.
# Diagonal rotors share a spin sign.
rotors:
  - {position: [0.0304, 0.0304, 0.0], spin: -1}
  - {position: [-0.0304, 0.0304, 0.0], spin: 1}
  - {position: [-0.0304, -0.0304, 0.0], spin: -1}
  - {position: [0.0304, -0.0304, 0.0], spin: 1}
c_f: 2.3e-8          # k_eta, N/(rad/s)^2 (RotorPy)
c_d: 7.8e-10         # k_m, N*m/(rad/s)^2 (RotorPy)
# Motor time constant. Published values for this vehicle span 12.5-72 ms: RotorPy (Folk et al.
# 2023, crazyflie_params.py, 'tau_m') gives 0.072 s; CrazyS (Silano et al. 2018) gives 12.5 ms up
# and 25 ms down, which are the RotorS defaults its Hummingbird file also carries, not a Crazyflie
# measurement. Foerster 2015 identified the motors' transfer function, but we could not reach its
# figures. We keep RotorPy's 72 ms, the slow end (the conservative one for control), and test
# that the default gains meet the flight targets at 12.5, 25 and 72 ms
# (tests/test_flight_quality.cpp, CrazyflieMotorLag); they do not at 100 ms.
motor_tau: 0.072     # s
w_min: 0.0           # rad/s (RotorPy)
w_max: 2500.0        # rad/s (RotorPy)
drag:
  linear: [0.0, 0.0, 0.0]               # N/(m/s)
  rotor: [9.1785e-7, 9.1785e-7, 10.311e-7]  # N/((rad/s)*(m/s)), times sum |w_i| (gym-pybullet-drones)
collision:
  half_extents: [0.045, 0.045, 0.015]   # m (CHOSEN: frame plus props)
prop_radius: 0.0231  # m (gym-pybullet-drones 2.31348e-2): rendering and ground effect
# Rotor + propeller inertia, J_r: the published Crazyflie 2.0 model of CrazyS (G. Silano et al.,
# "CrazyS: a software-in-the-loop platform for the Crazyflie 2.0 nano-quadcopter", MED 2018;
# rotors_description/urdf/crazyflie2.xacro): a 0.5 g rotor as a 22.5 x 7 x 3 mm cuboid, whose
# moment about the spin axis is m (0.0225^2 + 0.007^2) / 12 = 2.31e-8 kg*m^2 (CrazyS multiplies
# it by its rotor slow-down factor of 50 for Gazebo only; this is the physical value). Our own
# estimate with the coreless motor's rotor was 5.8e-8, the same order; either is below 0.4 % of
# the airframe's smallest moment.
rotor_inertia: 2.31e-8   # kg*m^2
# Attitude: RotorPy's SE(3) gains, per unit inertia (kp_att 544, kd_att 46.64), times its J.
# Position: found by the sweep of tools/tune.py against the flight targets (README, "Default
# tuning"): omega_n = sqrt(kp/m) = 4 rad/s in x, y, with the integrator fed the error clamped to
# 3 cm (i_zone). Higher kd (0.19) is worse, not better: with the 72 ms motor lag it nears a
# limit cycle (push recovery 2.8 cm instead of 1.0).
controller:
  type: cascaded
  rate_hz: 500
  position_rate_hz: 250
  attitude: geometric
  gains:
    kp: [0.43, 0.43, 0.5]
    ki: [0.15, 0.15, 0.3]
    kd: [0.16, 0.16, 0.24]
    i_limit: 0.1
    i_zone: 0.03
    brake_accel: 3.0          # m/s^2: approach no faster than 0.3 g can brake (1 m x step settles in 1.26 s, was 1.80; a 4 m step overshoots 1.1 %, was 23.6)
    tilt_limit: 0.6
    k_R: [7.78e-3, 7.78e-3, 7.86e-3]
    k_w: [8.0e-4, 8.0e-4, 1.35e-3]
  # Hover LQR weights by Bryson's rule: 0.1 m, 0.5 m/s, 0.2 rad, 2 rad/s; inputs 0.1 N and
  # 2e-3 N*m.
  lqr:
    q: [100, 100, 100, 4, 4, 4, 25, 25, 25, 0.25, 0.25, 0.25]
    r: [100, 2.5e5, 2.5e5, 2.5e5]
# The airframe's own sensors, which a drone takes by name (`sensors: [imu]`, or
# `{from: imu, rate_hz: 250}` in a slower world). The IMU is the Crazyflie 2.1's Bosch BMI088
# (the 2.0 carried an InvenSense MPU-9250), white-noise densities the typical figures of Bosch's
# data sheet BST-BMI088-DS001 (rev. 1.3, 2018; section 1, specification): accelerometer output
# noise 175 ug/sqrt(Hz) = 175e-6 * 9.80665 = 1.716e-3 m/s^2/sqrt(Hz); gyroscope rate noise
# 0.014 deg/s/sqrt(Hz) = 2.443e-4 rad/s/sqrt(Hz). The data sheet gives no bias random walk.
# CHOSEN: the ADIS16448 defaults of RotorS' IMU plugin, which PX4's SITL also carries
# (gyro 2 * 4 deg/h/sqrt(h) -> 3.8785e-5 rad/s^2/sqrt(Hz), accel 2 * 3e-3 m/s^3/sqrt(Hz)).
# 500 Hz: the rate of the controller here (the firmware reads the BMI088 at 1 kHz).
sensors:
  - {type: imu, name: imu, rate_hz: 500, position: [0, 0, 0],
     accel_noise_density: 1.716e-3, gyro_noise_density: 2.443e-4,
     accel_random_walk: 6.0e-3, gyro_random_walk: 3.8785e-5}
