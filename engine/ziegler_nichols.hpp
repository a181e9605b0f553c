// Ziegler-Nichols tuning of one position axis, in simulation (the lesson's recipe):
// with K_i = K_d = 0 on that axis, raise K_p until the response to a small step neither decays
// nor grows (sustained oscillation): that K_p is K_u, the oscillation period T_u. Then the classic
// rule K_p = 0.6 K_u, K_i = 1.2 K_u / T_u, K_d = 0.075 K_u T_u.
// K_u is found by bisection (in log K_p) on the peak-to-peak growth ratio of the simulated
// response, with the drone's real model, motors, attitude loop and rates.
#pragma once

#include <string>
#include <vector>

#include "controllers/pid.hpp"
#include "engine/scene.hpp"

namespace dronesim {

struct ZnTrial {
  double kp = 0.0;
  double growth = 0.0;  ///< mean ratio of successive oscillation peaks (1 = sustained)
  double period = 0.0;  ///< s
};

struct ZieglerNicholsResult {
  bool found = false;
  double ku = 0.0;       ///< ultimate gain, N/m
  double tu = 0.0;       ///< ultimate period, s
  ctrl::PidGains gains;  ///< the classic rule
  std::vector<ZnTrial> trials;
};

/// axis: 0 = x, 1 = y, 2 = z. The drone flies alone (other drones and events removed).
ZieglerNicholsResult ziegler_nichols(const Scene& scene, int drone, int axis);

/// The most physics ticks ziegler_nichols can take on this scene (every trial to its end), for
/// the run budget.
double ziegler_nichols_max_ticks(const Scene& scene);

}  // namespace dronesim
