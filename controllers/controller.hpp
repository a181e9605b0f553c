// One controller contract (as in the Crazyflie firmware): state + setpoint -> wrench, at the
// controller's own rate, with reset. Every drone owns one instance; types are picked by name.
//
//   open_loop : hover feed-forward only, wrench = [m g, 0, 0, 0] (no feedback at all)
//   cascaded  : position PID (outer, position_rate_hz) -> attitude (inner, rate_hz) -> wrench;
//               attitude law "geometric" (Lee 2010 on SO(3)) or "euler" (naive ZYX PD)
//   lqr       : hover LQR, see controllers/lqr.hpp
//   external  : commands from outside (the Python module, learning setups), one of
//               rotors: w1..w4, rad/s, applied as motor commands (the mixer is bypassed);
//               wrench: [T (N), tau_B (N*m)], through the mixer;
//               ctbr:   collective thrust T (N) and body rates w_d (rad/s), through a body-rate
//                       loop tau = J K_w (w_d - w) + w x J w, then the mixer
#pragma once

#include <cstddef>

#include <memory>
#include <string>
#include <string_view>

#include "controllers/attitude_control.hpp"
#include "controllers/position_control.hpp"
#include "controllers/types.hpp"

namespace dronesim::ctrl {
struct LqrDesign;
}

namespace dronesim::ctrl {

enum class ControllerType { open_loop, cascaded, lqr, external };
enum class ExternalInput { rotors, wrench, ctbr };
enum class AttitudeLaw { geometric, euler };

/// Parses "open_loop" | "cascaded" | "lqr"; returns false for an unknown name.
bool parse_controller_type(std::string_view name, ControllerType& out);
/// Parses "rotors" | "wrench" | "ctbr".
bool parse_external_input(std::string_view name, ExternalInput& out);
const char* to_string(ExternalInput input);
/// Parses "geometric" | "euler".
bool parse_attitude_law(std::string_view name, AttitudeLaw& out);
const char* to_string(ControllerType type);

struct LqrSettings {
  /// State weights for x = [p(3), v(3), rotation vector(3), w_B(3)].
  Eigen::Matrix<double, 12, 1> q = (Eigen::Matrix<double, 12, 1>() << 10, 10, 10, 1, 1, 1, 1, 1, 1, 0.1, 0.1, 0.1).finished();
  /// Input weights for u = [thrust - m g (N), tau (N*m)].
  Eigen::Vector4d r{1.0, 10.0, 10.0, 10.0};
  /// Multiplies the optimal K (1 = optimal; other values only to show that they cost more).
  double gain_scale = 1.0;
};

struct ControllerConfig {
  ControllerType type = ControllerType::cascaded;
  double rate_hz = 500.0;           ///< inner-loop (attitude / LQR) rate, Hz
  double position_rate_hz = 250.0;  ///< outer-loop rate, Hz (an integer divisor of rate_hz)
  AttitudeLaw attitude = AttitudeLaw::geometric;
  PositionGains position;
  AttitudeGains attitude_gains;
  LqrSettings lqr;
  ExternalInput input = ExternalInput::wrench;  ///< external: what the commands are
  Eigen::Vector3d rate_gain{20.0, 20.0, 10.0};  ///< external ctbr: body-rate loop gains K_w, 1/s
};

/// What the controller last computed, for telemetry and the GUI.
struct ControllerDiagnostics {
  Eigen::Matrix3d R_d = Eigen::Matrix3d::Identity();   ///< desired attitude
  Eigen::Vector3d integral = Eigen::Vector3d::Zero();  ///< position I terms, N
  /// The vertical force the position loop asked for exceeds the thrust limit (reported in
  /// telemetry's `saturated` with the mixer's clipping).
  bool thrust_limited = false;
  double state_cost = 0.0;    ///< LQR: integral of x^T Q x so far
  double control_cost = 0.0;  ///< LQR: integral of u^T R u so far

  /// Angle between an attitude and the last desired one, rad (computed on demand: it is only
  /// needed when logging, not on every control step).
  double attitude_error(const Eigen::Quaterniond& q_WB) const;
};

class Controller {
 public:
  virtual ~Controller() = default;

  /// One control step; the caller invokes it every 1/rate_hz() seconds of simulated time.
  virtual Wrench update(const State& x, const Setpoint& sp) = 0;
  virtual void reset() = 0;
  /// New gains while running: the integral states carry over, so the output does not jump.
  virtual void set_config(const ControllerConfig& config) = 0;
  /// sizeof the whole object, so that its owner can ask the caches for it ahead of update()
  /// (a large swarm's controllers lie beyond them).
  virtual std::size_t object_bytes() const = 0;

  /// The mixer's verdict on the last command: true when it had to clip (for anti-windup).
  void report_saturation(bool saturated) { saturated_ = saturated; }

  double rate_hz() const { return config_.rate_hz; }
  const ControllerConfig& config() const { return config_; }
  const ControllerDiagnostics& diagnostics() const { return diag_; }

 protected:
  Controller(const ControllerConfig& config, const VehicleParams& vehicle) : config_(config), vehicle_(vehicle) {}

  ControllerConfig config_;     ///< rates and gains
  VehicleParams vehicle_;       ///< mass, inertia, gravity, thrust limit
  bool saturated_ = false;      ///< mixer clipped the previous command
  ControllerDiagnostics diag_;  ///< last internal targets
};

/// Hover feed-forward only.
class OpenLoopController final : public Controller {
 public:
  OpenLoopController(const ControllerConfig& config, const VehicleParams& vehicle) : Controller(config, vehicle) {}
  Wrench update(const State& x, const Setpoint& sp) override;
  void reset() override {}
  void set_config(const ControllerConfig& config) override { config_ = config; }
  std::size_t object_bytes() const override { return sizeof(*this); }
};

/// Position PID -> geometric (or Euler PD) attitude -> wrench.
class CascadedController final : public Controller {
 public:
  CascadedController(const ControllerConfig& config, const VehicleParams& vehicle);
  Wrench update(const State& x, const Setpoint& sp) override;
  void reset() override;
  void set_config(const ControllerConfig& config) override;
  std::size_t object_bytes() const override { return sizeof(*this); }
  /// Sets the position integrators (N), e.g. to linearise the closed loop.
  void set_integral(const Eigen::Vector3d& i) { position_.set_integral(i); }

 private:
  PositionController position_;  ///< outer loop
  AttitudeTarget target_;        ///< outer loop's last output
  int outer_every_ = 1;          ///< inner steps per outer step
  long inner_steps_ = 0;         ///< inner steps since reset
};

/// Flies what it is told: see "external" above. Until a command arrives it holds hover
/// (thrust m g, no torque; for rotors, the world mixes that wrench).
class ExternalController final : public Controller {
 public:
  ExternalController(const ControllerConfig& config, const VehicleParams& vehicle) : Controller(config, vehicle) {}
  Wrench update(const State& x, const Setpoint& sp) override;
  void reset() override;
  void set_config(const ControllerConfig& config) override { config_ = config; }
  std::size_t object_bytes() const override { return sizeof(*this); }
  /// rotors: [w1..w4] rad/s; wrench: [T, tau_x, tau_y, tau_z]; ctbr: [T, w_x, w_y, w_z] (body).
  void set_command(const Eigen::Vector4d& u) {
    command_ = u;
    given_ = true;
  }
  const Eigen::Vector4d& command() const { return command_; }
  /// False until the first set_command (rotors: the world mixes the hover wrench meanwhile).
  bool given() const { return given_; }

 private:
  Eigen::Vector4d command_ = Eigen::Vector4d::Zero();
  bool given_ = false;
};

/// Why a configuration cannot be flown ("" when it can): non-finite values, negative gains,
/// non-positive rates or weights, a tilt limit outside (0, pi/2], an outer rate that does not
/// divide the inner one. Checked again by the world before a live change takes effect.
std::string validate(const ControllerConfig& config);
/// The same, and the control rate must divide the physics rate (the one rate check for files,
/// the window's edits and the world).
std::string validate(const ControllerConfig& config, double physics_hz);

/// base_hz / rate is a whole number >= 1 (controllers run every N physics ticks).
bool divides_rate(double rate, double base_hz);

/// A number as a person would write it (%g), for messages.
std::string format_number(double v);

/// Builds the controller a scene names (LQR solves its Riccati equation here).
/// Throws std::invalid_argument when an LQR design has no stabilizing solution.
/// `design`: a hover LQR already solved for this config's weights and vehicle (the scene loader
/// solves each model and weights once); null to solve it here.
std::unique_ptr<Controller> make_controller(const ControllerConfig& config, const VehicleParams& vehicle,
                                            std::shared_ptr<const LqrDesign> design = nullptr);

}  // namespace dronesim::ctrl
