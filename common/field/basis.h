// Gaussian spatial basis of the threat field (Sec. 2.2, (2.2)) with its regions of significant
// support (Def. 1) and estimability (Def. 2). Pure geometry and evaluation; no estimation.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "field/grid.h"

namespace ipas::field {

enum class WidthFormula {
  kReleased,  // nu = r^2 / (2 ln(theta_guess / sigma)), r = (sqrt(2)/2) d  (authors' code)
  kText,      // nu = ((sqrt(2)/6) d)^2                                      (Sec. 2.2 text)
};

struct BasisOptions {
  int n_p = 36;                 // number of bases, a perfect square >= 4
  WidthFormula width = WidthFormula::kReleased;
  double theta_guess = 5.0;     // order-of-magnitude guess of theta (released width formula)
  double noise_std = 0.1;       // sensor noise sigma (released width formula)
};

class BasisSet {
 public:
  // Centres on a sqrt(N_P) x sqrt(N_P) grid over [lo, hi]^2 including the boundary, indexed
  // x-fastest from the lower-left corner like grid vertices.
  BasisSet(const BasisOptions& options, double lo, double hi);

  int size() const { return static_cast<int>(centres_.rows()); }
  int side() const { return side_; }
  double spacing() const { return spacing_; }
  Eigen::Vector2d centre(int n) const { return centres_.row(n).transpose(); }
  const Eigen::MatrixX2d& centres() const { return centres_; }
  double nu(int n) const { return nu_[n]; }
  const Eigen::VectorXd& nu() const { return nu_; }

  // (2.2) phi_n(x) = exp(-|x - xbar_n|^2 / (2 nu_n)).
  double Phi(int n, const Eigen::Vector2d& x) const;
  Eigen::VectorXd Phi(const Eigen::Vector2d& x) const;
  // Rows Phi(x_i)^T for every grid vertex: N_G x N_P.
  Eigen::MatrixXd DesignMatrix(const Grid& grid) const;

  // Def. 1: radius 3 sqrt(nu_n).
  double SupportRadius(int n) const { return 3.0 * std::sqrt(nu_[n]); }
  bool InSupport(int n, const Eigen::Vector2d& x) const;
  // Def. 2: radius (1 - 1/sqrt(2)) * min centre spacing.
  double EstimabilityRadius() const { return (1.0 - 1.0 / std::sqrt(2.0)) * spacing_; }
  bool InEstimability(int n, const Eigen::Vector2d& x) const;

  // Our reading of (2.5) (docs/ALGORITHMS.md, Estimation): a sensor at x identifies the nearest
  // basis among those whose region of support holds x (ties: lower index). Returns -1 when no
  // support holds x.
  int Identify(const Eigen::Vector2d& x) const;

 private:
  int side_;
  double spacing_;
  Eigen::MatrixX2d centres_;
  Eigen::VectorXd nu_;
};

}  // namespace ipas::field
