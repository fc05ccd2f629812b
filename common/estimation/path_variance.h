// Path-cost variance (2.12) and the termination thresholds eps1 (2.13), eps2 (2.14) and the
// information-form criterion (2.19)-(2.21). Pure Eigen.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace ipas::estimation {

enum class VarianceMode {
  kPaper,  // (2.12): sum_i Phi(x_vi)^T P Phi(x_vi), start vertex included, no cross terms
  kExact,  // s = sum_i Phi(x_vi); Var = s^T P s (includes the terms (2.12) drops)
};

// Sum over the path's vertices (start included) of Phi^T M Phi in the given mode, where the
// rows of h are Phi(x_v)^T for every grid vertex v. M is P for a variance, P_grid for eps1/eps2
// (divided by lambda^2), or an information matrix for (2.21).
double PathQuadratic(const Eigen::MatrixXd& h, const std::vector<int>& path,
                     const Eigen::MatrixXd& m, VarianceMode mode);

// P_grid = (H_grid^T R^-1 H_grid)^-1 with R = sigma^2 I: one measurement at every grid point.
// Throws std::invalid_argument when H_grid^T H_grid is not positive definite (more columns than
// rows, or columns dependent in floating point).
Eigen::MatrixXd GridCovariance(const Eigen::MatrixXd& h_grid, double sigma);

}  // namespace ipas::estimation
