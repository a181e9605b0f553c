// Quadrotor models from URDF, as gym-pybullet-drones and RotorS / CrazyS describe theirs.
//
// The links, joints and inertials are read by urdfdom (Debian's liburdfdom-dev); what URDF has
// no element for is read from the same file with TinyXML, the parser urdfdom itself uses here,
// which also gives the line and column of each element for error messages:
//
//  - gym-pybullet-drones: <properties arm kf km thrust2weight prop_radius drag_coeff_xy
//    drag_coeff_z gnd_eff_coeff max_speed_kmh dw_coeff_1..3/> under <robot>. kf and km are per
//    RPM^2 there (its rotor speeds are RPM): c_f = kf (60 / 2 pi)^2 per (rad/s)^2, and c_d the
//    same of km. w_max = sqrt(thrust2weight m g / (4 c_f)), the speed its thrust2weight names.
//    Its motors follow their command at once: motor_tau = 0. Rotors are at the links prop0_link
//    .. prop3_link (joint origins plus inertial origins, as cf2x.urdf places them), or else from
//    `arm` in its "x" layout (rotors at +-arm/sqrt 2) or, for cf2p.urdf or layout="+", its "+"
//    layout; the yaw signs are its -, +, -, + of rotors 0..3.
//  - RotorS / CrazyS (xacro expanded to URDF): a gazebo motor-model <plugin> per rotor with
//    jointName, turningDirection, motorConstant (N/(rad/s)^2), momentConstant (m: c_d =
//    momentConstant c_f), timeConstantUp / Down (motor_tau: their mean), maxRotVelocity
//    (rad/s); the rotor sits at its joint's origin and its link's izz is rotor_inertia.
//
// Mass and inertia are every link's inertial, composed about the common centre of mass (the
// body frame's origin, so rotor positions are taken relative to it). The body axes must be
// principal: products of inertia above 1 % of the largest moment are refused. The collision box
// is the base link's box or cylinder. A URDF carries no controller: its gains are the
// Crazyflie's (assets/drones/crazyflie.yaml), scaled per unit mass and inertia, which keeps
// their closed-loop poles. Every model then passes check_model as the YAML ones do.
#pragma once

#include <string>

#include "drones/model.hpp"

namespace dronesim {

/// Errors are InputError at the element's line and column (the field names the element).
QuadrotorModel load_urdf_model(const std::string& path);

}  // namespace dronesim
