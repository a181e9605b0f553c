#include "controllers/care.hpp"

#include <cmath>
#include <limits>

namespace dronesim::ctrl {

Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C) {
  // vec(A^T X + X A) = (I (x) A^T + A^T (x) I) vec(X)
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n * n, n * n);
  const Eigen::MatrixXd At = A.transpose();
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      // block (i, j) of I (x) A^T is delta_ij A^T; of A^T (x) I is A^T(i, j) I
      if (i == j) L.block(i * n, j * n, n, n) += At;
      L.block(i * n, j * n, n, n) += At(i, j) * I;
    }
  }
  const Eigen::VectorXd c = Eigen::Map<const Eigen::VectorXd>(C.data(), n * n);
  const Eigen::VectorXd x = L.partialPivLu().solve(-c);
  Eigen::MatrixXd X = Eigen::Map<const Eigen::MatrixXd>(x.data(), n, n);
  return 0.5 * (X + X.transpose());
}

double care_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                     const Eigen::MatrixXd& P, bool relative) {
  const Eigen::MatrixXd PGP = P * B * R.ldlt().solve(B.transpose()) * P;
  const double r = (A.transpose() * P + P * A - PGP + Q).norm();
  if (!relative) return r;
  const double size = Q.norm() + 2.0 * A.norm() * P.norm() + PGP.norm();
  return size > 0.0 ? r / size : r;
}

double spectral_abscissa(const Eigen::MatrixXd& A) {
  if (A.size() == 0) return -std::numeric_limits<double>::infinity();
  return Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues().real().maxCoeff();
}

double lqr_cost(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                const Eigen::MatrixXd& K, const Eigen::VectorXd& x0) {
  const Eigen::MatrixXd Acl = A - B * K;
  if (spectral_abscissa(Acl) >= 0.0) return std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd P = solve_lyapunov(Acl, Q + K.transpose() * R * K);
  return x0.dot(P * x0);
}

CareSolution solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  const Eigen::Index n = A.rows();
  CareSolution out;
  const Eigen::MatrixXd R_inv_Bt = R.ldlt().solve(B.transpose());
  const Eigen::MatrixXd G = B * R_inv_Bt;

  // Sign function of the Hamiltonian.
  Eigen::MatrixXd Z(2 * n, 2 * n);
  Z << A, -G, -Q, -A.transpose();
  for (int k = 0; k < 100; ++k) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Z);
    const double det = std::abs(lu.determinant());
    if (!(det > 0.0) || !std::isfinite(det)) return out;
    const double c = std::pow(det, 1.0 / static_cast<double>(2 * n));
    const Eigen::MatrixXd next = 0.5 * (Z / c + c * lu.inverse());
    const double change = (next - Z).norm() / std::max(1.0, Z.norm());
    Z = next;
    out.sign_iterations = k + 1;
    if (change < 1e-13) break;
  }
  // (W + I) [I; P] = 0  =>  [W12; W22 + I] P = -[W11 + I; W21]
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd lhs(2 * n, n), rhs(2 * n, n);
  lhs << Z.topRightCorner(n, n), Z.bottomRightCorner(n, n) + I;
  rhs << Z.topLeftCorner(n, n) + I, Z.bottomLeftCorner(n, n);
  Eigen::MatrixXd P = lhs.colPivHouseholderQr().solve(-rhs);
  P = 0.5 * (P + P.transpose());

  // Newton-Kleinman refinement from the (stabilizing) sign-function solution.
  for (int k = 0; k < 20; ++k) {
    const Eigen::MatrixXd K = R_inv_Bt * P;
    const Eigen::MatrixXd Acl = A - B * K;
    if (spectral_abscissa(Acl) >= 0.0) break;
    const Eigen::MatrixXd P_next = solve_lyapunov(Acl, Q + K.transpose() * R * K);
    const double change = (P_next - P).norm() / std::max(1.0, P.norm());
    P = P_next;
    out.newton_iterations = k + 1;
    if (change < 1e-14) break;
  }
  out.P = P;
  out.K = R_inv_Bt * P;
  out.residual = care_residual(A, B, Q, R, P);
  out.relative_residual = care_residual(A, B, Q, R, P, true);
  out.ok = P.allFinite() && out.relative_residual < 1e-8 && spectral_abscissa(A - B * out.K) < 0.0;
  return out;
}

}  // namespace dronesim::ctrl
