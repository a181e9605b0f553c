#include "controllers/pid.hpp"

#include <algorithm>
#include <cmath>

namespace dronesim::ctrl {

double Pid::filtered_derivative(double raw, double dt) {
  // The first derivative there is seeds the low-pass (no lag from a zero start); each later one
  // moves it by d_k = d_{k-1} + dt / (tau_d + dt) (raw - d_{k-1}), the backward-Euler step of
  // tau_d d' = raw - d.
  const double d = tau_d_ > 0.0 && has_d_ ? d_filtered_ + dt / (tau_d_ + dt) * (raw - d_filtered_) : raw;
  d_filtered_ = d;
  has_d_ = true;
  return d;
}

double Pid::update_with_rates(double r, double y, double r_dot, double y_dot, double dt, bool external_saturation) {
  const double d = filtered_derivative(r_dot - y_dot, dt);
  prev_y_ = y;
  has_prev_ = true;
  return finish(r - y, d, dt, external_saturation);
}

double Pid::update(double r, double y, double dt, bool external_saturation) {
  // The first sample has no difference to take: no D term yet.
  const double d = has_prev_ ? filtered_derivative(-(y - prev_y_) / dt, dt) : 0.0;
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
  has_d_ = false;
  p_term_ = d_term_ = 0.0;
  output_saturated_ = false;
}

}  // namespace dronesim::ctrl
