// Continuous algebraic Riccati and Lyapunov equations, and LQR gains.
//
//   CARE:  A^T P + P A - P B R^-1 B^T P + Q = 0,   K = R^-1 B^T P
//   Lyapunov: A^T X + X A + C = 0
// Method: the matrix sign function of the Hamiltonian [[A, -B R^-1 B^T], [-Q, -A^T]] with
// determinant scaling (Byers 1987) gives the stable invariant subspace [I; P]; P is then refined
// by Newton-Kleinman steps (each a Lyapunov solve, here by the Kronecker form, fine for n <= 20),
// which brings the residual down to round-off. Works when (A, B) is stabilizable and (Q^1/2, A)
// detectable (no Hamiltonian eigenvalues on the imaginary axis).
#pragma once

#include <Eigen/Dense>

namespace dronesim::ctrl {

struct CareSolution {
  Eigen::MatrixXd P;               ///< stabilizing solution, symmetric positive (semi)definite
  Eigen::MatrixXd K;               ///< optimal gain R^-1 B^T P
  double residual = 0.0;           ///< Frobenius norm of the CARE residual
  double relative_residual = 0.0;  ///< residual / (|Q| + 2 |A| |P| + |P B R^-1 B^T P|): backward error
  bool ok = false;                 ///< converged, finite, closed loop stable
  int sign_iterations = 0;
  int newton_iterations = 0;
};

CareSolution solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

/// Solves A^T X + X A + C = 0 (A stable for a unique solution).
Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C);

/// ||A^T P + P A - P B R^-1 B^T P + Q||_F (relative: divided by the size of its terms).
double care_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                     const Eigen::MatrixXd& P, bool relative = false);

/// Infinite-horizon cost x0^T P_K x0 of u = -K x from x0: (A-BK)^T P_K + P_K (A-BK) + Q + K^T R K = 0.
/// Infinity when A - BK is not stable.
double lqr_cost(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                const Eigen::MatrixXd& K, const Eigen::VectorXd& x0);

/// Largest real part of the eigenvalues.
double spectral_abscissa(const Eigen::MatrixXd& A);

}  // namespace dronesim::ctrl
