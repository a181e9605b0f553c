// Hover LQR: u = -K z about the hover point, K = R^-1 B^T P from the CARE of the model's own
// hover linearisation (controllers/linearize.hpp), plus gravity feed-forward.
//
// The simulator's motors lag their commands (time constant tau), so the design uses the
// rigid-body model (12 states) augmented with the produced wrench w (4 states):
//   x_dot = A x + B w,   w_dot = (u - w) / tau        z = [x, w], u = commanded wrench deviation
// and the controller predicts w from its own past commands with the same lag (exact up to
// saturation). With tau = 0 it is the plain 12-state design. Runs at rate_hz; accumulates the cost
// J = integral of x^T Q x (state part) + u^T R u (control part) for summary.json.
#pragma once

#include "controllers/care.hpp"
#include "controllers/controller.hpp"
#include "controllers/linearize.hpp"

namespace dronesim::ctrl {

struct LqrDesign {
  Linearization plant;        ///< rigid-body A (12 x 12), B (12 x 4) at hover
  Eigen::MatrixXd A, B;       ///< the design model (augmented with the motor lag when tau > 0)
  Eigen::MatrixXd Q, R;       ///< weights (zero on the wrench states)
  CareSolution care;          ///< P, K, residual
  Eigen::MatrixXd K;          ///< gain in use (scaled), 4 x 12 or 4 x 16
  bool motor_states = false;  ///< the design includes the motor lag
};

/// Solves the hover LQR for a vehicle and weights; care.ok tells whether it succeeded.
LqrDesign design_hover_lqr(const VehicleParams& vehicle, const LqrSettings& settings);

class LqrController final : public Controller {
 public:
  /// `design`, when given, must be design_hover_lqr(vehicle, config.lqr): it is used as is.
  LqrController(const ControllerConfig& config, const VehicleParams& vehicle, std::shared_ptr<const LqrDesign> design = nullptr);
  Wrench update(const State& x, const Setpoint& sp) override;
  void reset() override;
  void set_config(const ControllerConfig& config) override;
  std::size_t object_bytes() const override { return sizeof(*this); }
  const LqrDesign& design() const { return design_; }
  /// The longest position error the linear law sees, m (farther setpoints are approached
  /// through a reference this far along the error). The lesson's 1 m steps are within it.
  static constexpr double kMaxPositionError = 1.0;

 private:
  void install(const ControllerConfig& config, LqrDesign design);

  LqrDesign design_;
  Eigen::Vector4d wrench_ = Eigen::Vector4d::Zero();  ///< predicted produced wrench deviation
  double lag_alpha_ = 1.0;                            ///< 1 - exp(-dt/tau)
};

}  // namespace dronesim::ctrl
