// Linear dynamics of the time-varying threat parameters (Sec. 5.3): the diffusion
// model (5.13) with optional non-uniform diffusivity Lambda (6.1), its first-order
// discretisation (5.14)-(5.15), and the steady-state covariance P_inf of the discrete algebraic
// Riccati equation (Remark 4). Pure Eigen; no estimation loop, no DDS.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "field/basis.h"
#include "field/grid.h"

namespace ipas::field {

enum class DiffusionProjection {
  kCentres,  // released code: A^c = Lambda Phi_c^T L_c / ||Phi_c||_2^2 at the basis centres
  kGrid,     // least squares over the grid: A^c = Lambda (H^T H)^-1 H^T L_grid
};

struct DiffusionOptions {
  double alpha = 1e-3;                 // uniform diffusivity (released code)
  std::vector<double> alpha_per_basis;  // (6.1) Lambda = diag(alpha_n); empty: alpha everywhere
  double q = 0.01;                     // Q^c = q I (released code)
  DiffusionProjection projection = DiffusionProjection::kCentres;
};

// Laplacian of (2.2): lap phi_n(x) = phi_n(x) (|x - xbar_n|^2 / nu_n^2 - 2 / nu_n).
double BasisLaplacian(const BasisSet& basis, int n, const Eigen::Vector2d& x);

// (5.13)/(6.1) the continuous transition matrix A^c (N_P x N_P).
Eigen::MatrixXd DiffusionMatrix(const BasisSet& basis, const Grid& grid,
                                const DiffusionOptions& options);

struct DiscreteDynamics {
  Eigen::MatrixXd a;  // (5.14) A = I + A^c dt  (first order)
  Eigen::MatrixXd q;  // (5.15) Q = Q^c dt      (first order)
  double dt = 0.0;
};

DiscreteDynamics Discretise(const Eigen::MatrixXd& a_c, const Eigen::MatrixXd& q_c, double dt);

// Steady-state a-priori covariance of x_{k+1} = A x_k + w (w ~ N(0, Q)) observed by y = H x + v
// (v ~ N(0, R)): the stabilising solution of the DARE
//   P = A P A^T + Q - A P H^T (H P H^T + R)^-1 H P A^T,
// by the doubling algorithm. With H empty (0 rows) it is the Lyapunov equation P = A P A^T + Q
// (no measurements, e.g. during a reconfiguration phase). Throws std::runtime_error when the
// iteration does not converge (A unstable and unobserved).
Eigen::MatrixXd SteadyStateCovariance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q,
                                      const Eigen::MatrixXd& h, const Eigen::MatrixXd& r);

}  // namespace ipas::field
