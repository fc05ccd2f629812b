#include "estimation/path_variance.h"

#include <Eigen/Cholesky>
#include <stdexcept>
#include <string>

#include "util/check.h"

namespace ipas::estimation {

double PathQuadratic(const Eigen::MatrixXd& h, const std::vector<int>& path,
                     const Eigen::MatrixXd& m, VarianceMode mode) {
  const int n = static_cast<int>(path.size());
  if (n == 0) return 0.0;
  Eigen::MatrixXd hp(n, h.cols());
  for (int i = 0; i < n; ++i) hp.row(i) = h.row(path[i]);
  if (mode == VarianceMode::kExact) {
    const Eigen::VectorXd s = hp.colwise().sum().transpose();
    return s.dot(m * s);
  }
  // sum_i hp_i^T M hp_i = sum of the elementwise product of (hp M) and hp.
  const Eigen::MatrixXd hm = hp * m;
  return hm.cwiseProduct(hp).sum();
}

Eigen::MatrixXd GridCovariance(const Eigen::MatrixXd& h_grid, double sigma) {
  IPAS_DEMAND(sigma > 0.0);
  const Eigen::MatrixXd info = h_grid.transpose() * h_grid / (sigma * sigma);
  // H^T H is singular with more bases than grid points (the LDLT meets a zero pivot), and can
  // be indefinite in floating point when wide bases overlap (the LDLT passes, P has negative
  // variances): either way there is no P_grid.
  Eigen::LDLT<Eigen::MatrixXd> ldlt(info);
  if (ldlt.info() != Eigen::Success || Eigen::LLT<Eigen::MatrixXd>(info).info() != Eigen::Success)
    throw std::invalid_argument(
        "P_grid = (H^T R^-1 H)^-1 does not exist: H^T H of " + std::to_string(h_grid.cols()) +
        " bases on " + std::to_string(h_grid.rows()) +
        " grid points is not positive definite (the bases are not independent on the grid)");
  Eigen::MatrixXd p = ldlt.solve(Eigen::MatrixXd::Identity(info.rows(), info.cols()));
  return 0.5 * (p + p.transpose());
}

}  // namespace ipas::estimation
