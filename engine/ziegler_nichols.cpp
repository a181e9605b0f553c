#include "engine/ziegler_nichols.hpp"

#include <cmath>

#include "engine/world.hpp"

namespace dronesim {
namespace {

constexpr double kStep = 0.05;       // m, small enough to stay clear of saturation
constexpr double kDuration = 30.0;   // s
constexpr double kFirstGain = 0.05;  // x mass, N/m
constexpr double kLastGain = 1e4;    // x mass: the doubling search stops here
constexpr int kBisections = 24;

/// Simulates P-only control on `axis` at gain kp and measures the oscillation.
ZnTrial trial(const Scene& base, int axis, double kp) {
  Scene s = base;
  DroneDesc& d = s.drones[0];
  d.controller.type = ctrl::ControllerType::cascaded;
  d.controller.position.kp[axis] = kp;
  d.controller.position.ki[axis] = 0.0;
  d.controller.position.kd[axis] = 0.0;
  d.target = d.init.p_W;
  d.target[axis] += kStep;
  World w(s, 0);
  const long ticks = std::lround(kDuration * s.world.physics_hz);
  // Peaks of the error (local maxima of e, and of -e) after the first half-cycle.
  std::vector<double> peak_t, peak_v;
  double e_prev2 = 0.0, e_prev = 0.0;
  for (long k = 0; k < ticks; ++k) {
    w.step();
    if (w.drone(0).crashed) break;
    const double e = w.drone(0).quad->position()[axis] - d.target[axis];
    if (k >= 2 && e_prev > e_prev2 && e_prev >= e && e_prev > 0.0) {
      peak_t.push_back(w.time() - w.dt());
      peak_v.push_back(e_prev);
    }
    if (std::abs(e) > 100.0 * kStep) break;  // clearly growing
    e_prev2 = e_prev;
    e_prev = e;
  }
  ZnTrial t;
  t.kp = kp;
  if (w.drone(0).crashed || peak_v.size() < 3) {
    // No oscillation: it either settled without overshoot (stable) or ran away (unstable).
    t.growth = std::abs(e_prev) > kStep ? 10.0 : 0.0;
    return t;
  }
  t.growth = std::pow(peak_v.back() / peak_v.front(), 1.0 / static_cast<double>(peak_v.size() - 1));
  t.period = (peak_t.back() - peak_t.front()) / static_cast<double>(peak_t.size() - 1);
  return t;
}

}  // namespace

ZieglerNicholsResult ziegler_nichols(const Scene& scene, int drone, int axis) {
  Scene s = scene;
  s.drones = {scene.drones[drone]};
  s.events.clear();
  ZieglerNicholsResult r;
  double lo = kFirstGain * s.drones[0].model->mass, hi = lo;
  ZnTrial t = trial(s, axis, hi);
  r.trials.push_back(t);
  while (t.growth < 1.0 && hi < kLastGain * s.drones[0].model->mass) {
    lo = hi;
    hi *= 2.0;
    t = trial(s, axis, hi);
    r.trials.push_back(t);
  }
  if (t.growth < 1.0) return r;  // stable for every gain tried: no ultimate gain
  ZnTrial best = t;
  for (int i = 0; i < kBisections && hi / lo > 1.001; ++i) {
    const double mid = std::sqrt(lo * hi);
    const ZnTrial m = trial(s, axis, mid);
    r.trials.push_back(m);
    (m.growth < 1.0 ? lo : hi) = mid;
    if (m.period > 0.0) best = m;
  }
  r.found = best.period > 0.0;
  r.ku = std::sqrt(lo * hi);
  r.tu = best.period;
  r.gains = {0.6 * r.ku, 1.2 * r.ku / r.tu, 0.075 * r.ku * r.tu};
  return r;
}

double ziegler_nichols_max_ticks(const Scene& scene) {
  const double doublings = std::ceil(std::log2(kLastGain / kFirstGain)) + 1.0;
  return (doublings + kBisections) * std::round(kDuration * scene.world.physics_hz);
}

}  // namespace dronesim
