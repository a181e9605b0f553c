// Scalar PID with derivative on measurement, optional first-order low-pass on the D term,
// integrator clamp and anti-windup by conditional integration.
//
//   e = r - y
//   u = clamp(Kp*e + I + Kd*d, u_min, u_max)
//   I_{k+1} = clamp(I_k + Ki*e*dt, -i_limit, i_limit)    (skipped while saturated, see below)
//   d = r_dot - y_dot        (rates given: derivative on measurement, no kick on a step in r)
//   d = -(y_k - y_{k-1})/dt  (rates not given; none on the first sample)
//   either low-passed with time constant tau_d if > 0, the first derivative seeding the filter
//
// The integral state holds Ki*integral(e), so changing Ki while running moves no output
// (bumpless gain change). Conditional integration: while the output clamp or the caller
// (e.g. the mixer) reports saturation, the integral only moves if that reduces |I|.
#pragma once

#include <limits>

namespace dronesim::ctrl {

struct PidGains {
  double kp = 0.0;  ///< output units per error unit
  double ki = 0.0;  ///< output units per (error unit * s)
  double kd = 0.0;  ///< output units per (error unit / s)
};

struct PidLimits {
  double u_min = -std::numeric_limits<double>::infinity();   ///< output clamp, low
  double u_max = std::numeric_limits<double>::infinity();    ///< output clamp, high
  double i_limit = std::numeric_limits<double>::infinity();  ///< |integral term| bound, output units
  /// The integrator sees the error clamped to [-i_zone, i_zone] (error units): near the setpoint
  /// it learns the steady disturbance at full rate, while a large step's transient feeds it no
  /// faster than Ki i_zone (so no integrator tail after it), and a large steady offset is still
  /// removed, only slowly.
  double i_zone = std::numeric_limits<double>::infinity();
};

class Pid {
 public:
  Pid() = default;
  Pid(const PidGains& gains, const PidLimits& limits, double tau_d = 0.0) : gains_(gains), limits_(limits), tau_d_(tau_d) {}

  void set_gains(const PidGains& gains) { gains_ = gains; }
  void set_limits(const PidLimits& limits) { limits_ = limits; }
  /// Sets only the integrator's error clamp (see PidLimits::i_zone), e.g. per step.
  void set_i_zone(double i_zone) { limits_.i_zone = i_zone; }
  void set_derivative_filter(double tau_d) { tau_d_ = tau_d; }
  /// Enables or disables anti-windup (on by default; off only to show windup in a lesson).
  void set_anti_windup(bool on) { anti_windup_ = on; }
  const PidGains& gains() const { return gains_; }

  /// One step with measured rates (r_dot, y_dot) supplied. external_saturation is the caller's
  /// report that the actuator downstream saturated on the previous command.
  double update_with_rates(double r, double y, double r_dot, double y_dot, double dt, bool external_saturation = false);

  /// One step, derivative from successive measurements of y.
  double update(double r, double y, double dt, bool external_saturation = false);

  void reset();
  /// Sets the I term (output units), e.g. to linearise about a trimmed state.
  void set_integral(double i) { integral_ = i; }

  double integral() const { return integral_; }         ///< the I term, output units
  double p_term() const { return p_term_; }             ///< last P term
  double d_term() const { return d_term_; }             ///< last D term
  bool saturated() const { return output_saturated_; }  ///< last output hit the clamp

 private:
  double finish(double e, double d, double dt, bool external_saturation);
  /// The D term's signal: the raw derivative low-passed with tau_d (one filter for both updates).
  double filtered_derivative(double raw, double dt);

  // gains and limits
  PidGains gains_;           ///< Kp, Ki, Kd
  PidLimits limits_;         ///< output and integral bounds
  double tau_d_ = 0.0;       ///< D-term low-pass time constant, s (0: none)
  bool anti_windup_ = true;  ///< conditional integration on/off
  // state
  double integral_ = 0.0;    ///< Ki * integral of e, output units
  double d_filtered_ = 0.0;  ///< low-passed derivative signal
  double prev_y_ = 0.0;      ///< last measurement, for the finite-difference derivative
  bool has_prev_ = false;    ///< prev_y_ valid
  bool has_d_ = false;       ///< d_filtered_ valid (a derivative has been seen)
  // last outputs, for inspection and telemetry
  double p_term_ = 0.0;
  double d_term_ = 0.0;
  bool output_saturated_ = false;
};

}  // namespace dronesim::ctrl
