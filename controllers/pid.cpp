#include "controllers/pid.hpp"

#include <algorithm>
#include <cmath>

namespace dronesim::ctrl {

double Pid::update_with_rates(double r, double y, double r_dot, double y_dot, double dt,
                              bool external_saturation) {
  double d = r_dot - y_dot;
  if (tau_d_ > 0.0 && has_prev_) {
    const double alpha = dt / (tau_d_ + dt);
    d = d_filtered_ + alpha * (d - d_filtered_);
  }
  d_filtered_ = d;
  prev_y_ = y;
  has_prev_ = true;
  return finish(r - y, d, dt, external_saturation);
}

double Pid::update(double r, double y, double dt, bool external_saturation) {
  double d = 0.0;
  if (has_prev_) {
    const double raw = -(y - prev_y_) / dt;
    const double alpha = tau_d_ > 0.0 ? dt / (tau_d_ + dt) : 1.0;
    d = d_filtered_ + alpha * (raw - d_filtered_);
  }
  d_filtered_ = d;
  prev_y_ = y;
  has_prev_ = true;
  return finish(r - y, d, dt, external_saturation);
}

double Pid::finish(double e, double d, double dt, bool external_saturation) {
  p_term_ = gains_.kp * e;
  d_term_ = gains_.kd * d;
  const double raw = p_term_ + integral_ + d_term_;
  const double u = std::clamp(raw, limits_.u_min, limits_.u_max);
  output_saturated_ = u != raw;

  // Forward Euler: this output used the integral up to the previous step.
  const double step = gains_.ki * std::clamp(e, -limits_.i_zone, limits_.i_zone) * dt;
  const bool saturated = output_saturated_ || external_saturation;
  const bool unwinds = step * integral_ < 0.0;
  if (!anti_windup_ || !saturated || unwinds) {
    integral_ = std::clamp(integral_ + step, -limits_.i_limit, limits_.i_limit);
  }
  return u;
}

void Pid::reset() {
  integral_ = 0.0;
  d_filtered_ = 0.0;
  prev_y_ = 0.0;
  has_prev_ = false;
  p_term_ = d_term_ = 0.0;
  output_saturated_ = false;
}

}  // namespace dronesim::ctrl
