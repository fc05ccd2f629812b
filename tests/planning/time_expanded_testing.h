// Shared by the time-expanded planner tests (time_expanded*_test.cpp): an independent brute-force
// reference over every space-time path, random instances for every waiting policy, and the
// checks every returned path must pass.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "field/grid.h"
#include "planning/time_expanded.h"
#include "util/rng.h"

namespace ipas::planning::time_expanded_testing {

inline constexpr double kCostTol = 1e-9;
inline constexpr double kInf = std::numeric_limits<double>::infinity();

// The waiting cost of Fig. 3.1's policies, written out here independently of WaitCost::Cost.
inline double ReferenceWait(const WaitCost& w, int vertex, int layer, int waited) {
  switch (w.kind) {
    case WaitCost::Kind::kConstant:
      return w.alpha_w;
    case WaitCost::Kind::kLocation:
      return w.per_vertex[vertex];
    case WaitCost::Kind::kTime:
      return w.per_layer[layer];
    case WaitCost::Kind::kDuration:
      if (w.shape == WaitCost::Shape::kLinear) return w.alpha_w * waited;
      if (w.shape == WaitCost::Shape::kConcave) return w.alpha_w * std::sqrt(double(waited));
      return w.alpha_w * waited * waited;
  }
  return kInf;
}

// The released code's names: loose forbids a wait when (3.9) holds for any neighbour, strict
// only when it holds for every neighbour.
enum class BrutePrune { kNone, kLoose, kStrict };

// (3.9) for waiting at k from layer j to j+1 with cost alpha_w, then moving to l.
inline bool NoWaitConditionHolds(const Eigen::MatrixXd& c, double alpha_w, int k, int l, int j) {
  return alpha_w + c(j + 1, k) + c(j + 2, l) - c(j + 1, l) >= 0.0;
}

// Minimum (3.2) cost over every space-time path from (start, 0) that ends at its first arrival
// at the goal, by enumerating all of them. With a prune rule, a wait at (k, j) is allowed only
// where the rule does not forbid it (a wait that cannot be followed by a move is forbidden).
inline double BruteForceMinimum(const TimeExpandedProblem& p, BrutePrune prune, long* paths) {
  const field::Grid& g = *p.grid;
  const Eigen::MatrixXd& c = *p.threat;
  const int n_layers = static_cast<int>(c.rows());
  if (p.start == p.goal) return 0.0;
  double best = kInf;
  std::function<void(int, int, int, double)> dfs = [&](int v, int j, int waited, double cost) {
    if (j > 0 && v == p.goal) {
      ++*paths;
      best = std::min(best, cost);
      return;
    }
    if (j == n_layers - 1) return;
    std::array<int, 4> nb;
    const int k = g.Neighbours(v, nb);
    if (p.allow_wait) {
      const double wc = ReferenceWait(p.wait, v, j + 1, waited + 1);
      bool allowed = true;
      if (prune != BrutePrune::kNone) {
        if (j + 2 > n_layers - 1) {
          allowed = false;
        } else {
          bool any = false, all = true;
          for (int i = 0; i < k; ++i) {
            const bool holds = NoWaitConditionHolds(c, wc, v, nb[i], j);
            any = any || holds;
            all = all && holds;
          }
          allowed = prune == BrutePrune::kLoose ? !any : !all;
        }
      }
      if (allowed) dfs(v, j + 1, waited + 1, cost + c(j + 1, v) + wc);
    }
    for (int i = 0; i < k; ++i) dfs(nb[i], j + 1, 0, cost + c(j + 1, nb[i]) + p.alpha_m);
  };
  dfs(p.start, 0, 0, 0.0);
  return best;
}

inline WaitCost RandomPolicy(int which, int n, int n_layers, util::Rng& rng) {
  WaitCost w;
  w.alpha_w = rng.Uniform(0.0, 0.5);
  switch (which) {
    case 0:
      w.kind = WaitCost::Kind::kConstant;
      break;
    case 1:
      w.kind = WaitCost::Kind::kLocation;
      w.per_vertex.resize(n);
      for (int v = 0; v < n; ++v) w.per_vertex[v] = rng.Uniform(0.0, 0.5);
      break;
    case 2:
      w.kind = WaitCost::Kind::kTime;
      w.per_layer.resize(n_layers);
      for (double& x : w.per_layer) x = rng.Uniform(0.0, 0.5);
      break;
    default:
      w.kind = WaitCost::Kind::kDuration;
      w.shape = which == 3   ? WaitCost::Shape::kLinear
                : which == 4 ? WaitCost::Shape::kConcave
                             : WaitCost::Shape::kConvex;
      break;
  }
  return w;
}
inline constexpr int kPolicies = 6;
inline const char* PolicyName(int which) {
  static const char* names[] = {"constant",        "location",         "time",
                                "duration-linear", "duration-concave", "duration-convex"};
  return names[which];
}

// A threat table with a random level per vertex and a random trend in time, so that waiting
// pays on a good share of instances. Fading tables fall steeply everywhere until they reach 0,
// where (3.9) fails for every neighbour at once and even the loose pruning keeps waits.
inline Eigen::MatrixXd RandomThreat(int n, int n_layers, util::Rng& rng, bool fading = false) {
  Eigen::MatrixXd c(n_layers, n);
  for (int v = 0; v < n; ++v) {
    if (fading) {
      const double base = rng.Uniform(0.0, 4.0), slope = rng.Uniform(0.3, 1.0);
      for (int j = 0; j < n_layers; ++j) c(j, v) = std::max(0.0, base - slope * j);
      continue;
    }
    const double base = rng.Uniform(0.0, 2.0), slope = rng.Uniform(-0.5, 0.3);
    for (int j = 0; j < n_layers; ++j)
      c(j, v) = std::max(0.0, base + slope * j + rng.Uniform(0.0, 0.3));
  }
  return c;
}

struct Instance {
  std::unique_ptr<field::Grid> grid;
  Eigen::MatrixXd threat;
  TimeExpandedProblem problem;
};

// The problem points into the instance, so instances are built in place.
inline void MakeInstance(Instance* in, int n_r, int n_layers, int policy, util::Rng& rng,
                  bool fading = false) {
  in->grid = std::make_unique<field::Grid>(n_r);
  const int n = in->grid->size();
  in->threat = RandomThreat(n, n_layers, rng, fading);
  TimeExpandedProblem& p = in->problem;
  p.grid = in->grid.get();
  p.threat = &in->threat;
  p.start = static_cast<int>(rng.Below(n));
  p.goal = static_cast<int>(rng.Below(n));
  p.alpha_m = rng.Uniform(0.0, 1.0);
  p.wait = RandomPolicy(policy, n, n_layers, rng);
  p.allow_wait = true;
}

// Checks what every returned path must satisfy: it starts at the start at layer 0, takes unit
// steps or waits, ends at its first arrival at the goal, and its reported cost and wait count
// are those of its vertices.
inline void ExpectWellFormed(const TimeExpandedProblem& p, const TimedPath& r,
                             const std::string& what) {
  ASSERT_EQ(r.status, PlannerStatus::kExactSolution) << what;
  ASSERT_EQ(static_cast<int>(r.vertices.size()), r.arrival_layer + 1) << what;
  EXPECT_EQ(r.vertices.front(), p.start) << what;
  EXPECT_EQ(r.vertices.back(), p.goal) << what;
  int waits = 0;
  for (std::size_t j = 1; j < r.vertices.size(); ++j) {
    EXPECT_NE(r.vertices[j - 1], p.goal) << what << ": the path passes the goal at layer " << j - 1;
    const int steps = p.grid->ManhattanSteps(r.vertices[j - 1], r.vertices[j]);
    EXPECT_LE(steps, 1) << what;
    waits += steps == 0;
  }
  EXPECT_EQ(r.waits, waits) << what;
  if (!p.allow_wait) {
    EXPECT_EQ(waits, 0) << what;
  }
  EXPECT_NEAR(TimedPathCost(p, r.vertices), r.cost, kCostTol) << what;
  EXPECT_GT(r.expanded, 0) << what;
}

}  // namespace ipas::planning::time_expanded_testing
