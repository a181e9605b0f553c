#include "controllers/analysis.hpp"

#include <algorithm>
#include <cmath>

#include "controllers/linearize.hpp"
#include "controllers/lqr.hpp"

namespace dronesim::ctrl {

const char* to_string(Stability s) {
  switch (s) {
    case Stability::asymptotically_stable:
      return "asymptotically stable";
    case Stability::marginally_stable:
      return "marginally stable";
    case Stability::unstable:
      return "unstable";
  }
  return "?";
}

EigenReport analyse_eigenvalues(const Eigen::MatrixXd& A) {
  EigenReport r;
  const Eigen::Index n = A.rows();
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
  const double tol = 1e-7 * std::max(1.0, A.norm());
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    // Clean round-off so that 1e-17 prints as 0.
    r.eigenvalues.emplace_back(std::abs(ev[i].real()) < tol ? 0.0 : ev[i].real(), std::abs(ev[i].imag()) < tol ? 0.0 : ev[i].imag());
  }
  std::sort(r.eigenvalues.begin(), r.eigenvalues.end(),
            [](const auto& a, const auto& b) { return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag(); });

  double max_re = -1e300;
  for (const auto& l : r.eigenvalues) max_re = std::max(max_re, l.real());
  if (max_re > tol) {
    r.stability = Stability::unstable;
    r.verdict = "unstable: an eigenvalue has positive real part (" + std::to_string(max_re) + "), perturbations grow exponentially";
    return r;
  }
  if (max_re < -tol) {
    r.stability = Stability::asymptotically_stable;
    r.verdict = "asymptotically stable: every eigenvalue has negative real part (slowest decay rate " + std::to_string(-max_re) + " 1/s)";
    return r;
  }
  // Eigenvalues on the imaginary axis: compare algebraic and geometric multiplicity.
  const Eigen::MatrixXcd Ac = A.cast<std::complex<double>>();
  for (const auto& l : r.eigenvalues) {
    if (std::abs(l.real()) > tol) continue;
    const long algebraic = std::count_if(r.eigenvalues.begin(), r.eigenvalues.end(),
                                         [&](const auto& m) { return std::abs(m - l) < 1e-5 * std::max(1.0, A.norm()); });
    Eigen::JacobiSVD<Eigen::MatrixXcd> svd(Ac - l * Eigen::MatrixXcd::Identity(n, n));
    svd.setThreshold(1e-7);
    const long geometric = static_cast<long>(n - svd.rank());
    if (geometric < algebraic) {
      r.stability = Stability::unstable;
      const std::string where = l.imag() == 0.0 ? "0" : std::to_string(l.imag()) + "j";
      r.verdict = "unstable: eigenvalue " + where + " on the imaginary axis is repeated " + std::to_string(algebraic) +
                  " times with only " + std::to_string(geometric) +
                  " eigenvectors (a Jordan chain, like a double integrator): solutions grow like t^k";
      return r;
    }
  }
  r.stability = Stability::marginally_stable;
  r.verdict = "marginally stable: eigenvalues on the imaginary axis (non-defective), so perturbations neither decay nor grow";
  return r;
}

Eigen::MatrixXd cascaded_closed_loop(const ControllerConfig& config, const VehicleParams& vehicle) {
  ControllerConfig c = config;
  c.type = ControllerType::cascaded;
  c.position.d_filter_tau = 0.0;
  const Setpoint hover;  // at the origin, heading 0
  const auto F = [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
    const Vector12 x = z.head<12>();
    State s;
    s.p_W = x.segment<3>(0);
    s.v_W = x.segment<3>(3);
    const Eigen::Vector3d phi = x.segment<3>(6);
    s.q_WB = phi.norm() > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(phi.norm(), phi.normalized())) : Eigen::Quaterniond::Identity();
    s.w_B = x.segment<3>(9);
    CascadedController ctl(c, vehicle);
    ctl.set_integral(z.tail<3>());
    const Wrench w = ctl.update(s, hover);
    Eigen::VectorXd zd(15);
    zd.head<12>() = quad_dynamics(x, w.as_vector(), vehicle);
    // The PID integrates Ki * e with e = p_d - p.
    zd.tail<3>() = c.position.ki.cwiseProduct(hover.p_W - s.p_W);
    return zd;
  };
  return numerical_jacobian(F, Eigen::VectorXd::Zero(15));
}

std::vector<std::complex<double>> closed_loop_poles(const ControllerConfig& c, const VehicleParams& vehicle) {
  Eigen::MatrixXd A;
  if (c.type == ControllerType::cascaded) {
    A = cascaded_closed_loop(c, vehicle);
  } else {
    const LqrDesign d = design_hover_lqr(vehicle, c.lqr);
    if (c.type == ControllerType::open_loop || c.type == ControllerType::external) A = d.plant.A;
    else if (d.care.ok) A = d.A - d.B * d.K;
    else return {};
  }
  return analyse_eigenvalues(A).eigenvalues;
}

}  // namespace dronesim::ctrl
