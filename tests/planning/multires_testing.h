// Shared by the multiresolution planner tests (multires*_test.cpp): tolerances, random images,
// the whole-grid window, and a waiting-cost model written out independently of WaitCost::Cost.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "planning/time_expanded.h"
#include "util/rng.h"

namespace ipas::planning::multires_testing {

inline constexpr double kCoeffTol = 1e-12;  // Haar coefficients of O(1) images
inline constexpr double kFieldTol = 1e-12;  // reconstructed field values
inline constexpr double kCostTol = 1e-9;    // path costs summed over tens of steps

inline Eigen::MatrixXd RandomImage(int n, util::Rng& rng) {
  Eigen::MatrixXd m(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) m(r, c) = rng.Uniform(-1.0, 2.0);
  return m;
}

// Wait cost of the `waited`-th consecutive waiting step, written out independently of
// WaitCost::Cost for the two policies used here.
struct WaitModel {
  bool duration = false;  // false: constant alpha_w; true: alpha_w * waited (linear)
  double alpha_w = 0.0;
  double operator()(int waited) const { return duration ? alpha_w * waited : alpha_w; }
};

inline WaitCost ToWaitCost(const WaitModel& m) {
  WaitCost w;
  w.alpha_w = m.alpha_w;
  if (m.duration) {
    w.kind = WaitCost::Kind::kDuration;
    w.shape = WaitCost::Shape::kLinear;
  }
  return w;
}

inline std::vector<int> WholeGridWindow(int depth) { return std::vector<int>(depth, 1 << depth); }

}  // namespace ipas::planning::multires_testing
