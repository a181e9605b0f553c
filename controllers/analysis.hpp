// Stability analysis of linear(ised) systems: eigenvalues and what they say, and the
// closed-loop matrix of the cascaded controller around hover.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "controllers/controller.hpp"

namespace dronesim::ctrl {

enum class Stability { asymptotically_stable, marginally_stable, unstable };

struct EigenReport {
  std::vector<std::complex<double>> eigenvalues;  ///< sorted by real part, then imaginary
  Stability stability = Stability::unstable;
  std::string verdict;  ///< one sentence: which and why
};

/// Eigenvalues of A and the stability of x_dot = A x. Eigenvalues on the imaginary axis count
/// as marginal only when each has a full set of eigenvectors; a defective one (a Jordan chain,
/// as in a double integrator) grows like t^k and is unstable.
EigenReport analyse_eigenvalues(const Eigen::MatrixXd& A);

const char* to_string(Stability s);

/// Continuous-time closed loop of plant + cascaded controller at hover, linearised numerically:
/// z = [x (12, as in linearize.hpp), position integrators (3, N)], z_dot = A_cl z. The loops are
/// taken as continuous (their rates and the motor lag are left out), the D-term filter too.
Eigen::MatrixXd cascaded_closed_loop(const ControllerConfig& config, const VehicleParams& vehicle);

/// The closed-loop eigenvalues at hover that a configuration flies with: the cascaded loop's
/// (cascaded_closed_loop), LQR's A - B K (empty when the CARE has no stabilising solution), and
/// for open-loop and external control the plant's own (nothing closes the loop).
std::vector<std::complex<double>> closed_loop_poles(const ControllerConfig& config, const VehicleParams& vehicle);

}  // namespace dronesim::ctrl
