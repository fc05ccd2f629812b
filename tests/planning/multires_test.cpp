// The receding-horizon loop (multires.cc) against exact uniform-resolution optima, with and
// without the bypass, and its handling of tight deadlines and invalid input.
#include "planning/multires.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "field/grid.h"
#include "planning/time_expanded.h"
#include "util/rng.h"
#include "multires_testing.h"

namespace ipas::planning {
namespace {

using namespace multires_testing;

constexpr double kInf = std::numeric_limits<double>::infinity();

// threat(j, v) uniform in [lo, hi].
Eigen::MatrixXd RandomThreat(int n_layers, int n_vertices, util::Rng& rng, double lo = 0.05,
                             double hi = 1.0) {
  Eigen::MatrixXd t(n_layers, n_vertices);
  for (int j = 0; j < n_layers; ++j)
    for (int v = 0; v < n_vertices; ++v) t(j, v) = rng.Uniform(lo, hi);
  return t;
}

// Exact uniform-resolution optimum of (3.2) on G x T by a DP over (vertex, layer, consecutive
// waits), the goal reached at any layer; +inf if the goal cannot be reached by the last layer.
double UniformOptimum(const field::Grid& g, const Eigen::MatrixXd& threat, int start, int goal,
                      double alpha_m, bool allow_wait, const WaitModel& wait) {
  if (start == goal) return 0.0;
  const int nl = static_cast<int>(threat.rows()), nv = g.size();
  // best[(j * nv + v) * nl + w]
  std::vector<double> best(static_cast<std::size_t>(nl) * nv * nl, kInf);
  auto at = [&](int j, int v, int w) { return (static_cast<std::size_t>(j) * nv + v) * nl + w; };
  best[at(0, start, 0)] = 0.0;
  double opt = kInf;
  for (int j = 0; j + 1 < nl; ++j) {
    for (int v = 0; v < nv; ++v) {
      if (v == goal) continue;
      for (int w = 0; w <= j; ++w) {
        const double b = best[at(j, v, w)];
        if (b == kInf) continue;
        if (allow_wait) {
          double& t = best[at(j + 1, v, w + 1)];
          t = std::min(t, b + threat(j + 1, v) + wait(w + 1));
        }
        std::array<int, 4> nb;
        const int k = g.Neighbours(v, nb);
        for (int i = 0; i < k; ++i) {
          const double c = b + threat(j + 1, nb[i]) + alpha_m;
          double& t = best[at(j + 1, nb[i], 0)];
          t = std::min(t, c);
          if (nb[i] == goal) opt = std::min(opt, c);
        }
      }
    }
  }
  return opt;
}

// Every space-time path by depth-first enumeration (tiny instances only).
double BruteForceOptimum(const field::Grid& g, const Eigen::MatrixXd& threat, int start,
                         int goal, double alpha_m, bool allow_wait, const WaitModel& wait) {
  const int nl = static_cast<int>(threat.rows());
  double best = kInf;
  std::function<void(int, int, int, double)> dfs = [&](int v, int j, int w, double cost) {
    if (v == goal) {
      best = std::min(best, cost);
      return;
    }
    if (j + 1 >= nl) return;
    if (allow_wait) dfs(v, j + 1, w + 1, cost + threat(j + 1, v) + wait(w + 1));
    std::array<int, 4> nb;
    const int k = g.Neighbours(v, nb);
    for (int i = 0; i < k; ++i) dfs(nb[i], j + 1, 0, cost + threat(j + 1, nb[i]) + alpha_m);
  };
  dfs(start, 0, 0, 0.0);
  return best;
}

// (3.2) cost of an executed path, recomputed from its vertices alone.
double ExecutedCost(const field::Grid& g, const Eigen::MatrixXd& threat,
                    const std::vector<int>& path, double alpha_m, const WaitModel& wait) {
  double cost = 0.0;
  int waited = 0;
  for (std::size_t j = 1; j < path.size(); ++j) {
    if (path[j] == path[j - 1]) {
      ++waited;
      cost += threat(static_cast<long>(j), path[j]) + wait(waited);
    } else {
      EXPECT_EQ(g.ManhattanSteps(path[j - 1], path[j]), 1) << "jump at layer " << j;
      waited = 0;
      cost += threat(static_cast<long>(j), path[j]) + alpha_m;
    }
  }
  return cost;
}

// A bright disc between start and goal that fades (waiting pays), with a small tilt so that no
// two paths tie exactly (the disc alone is symmetric about the diagonal).
Eigen::MatrixXd FadingCentreThreat(int n, int n_layers, double fade_layers) {
  Eigen::MatrixXd t(n_layers, n * n);
  for (int j = 0; j < n_layers; ++j) {
    const double w = std::max(0.0, 1.0 - j / fade_layers);
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) {
        const double dx = (c + 0.5) / n - 0.5, dy = (r + 0.5) / n - 0.5;
        t(j, r * n + c) = 0.05 + 0.01 * (c + 2.0 * r) / n +
                          3.0 * w * std::exp(-(dx * dx + dy * dy) / (2 * 0.12 * 0.12));
      }
    }
  }
  return t;
}

// A band across the anti-diagonal, which every path from corner 0 to the opposite corner must
// cross, fading to nothing by layer fade_layers; tilted as above.
Eigen::MatrixXd FadingBarrierThreat(int n, int n_layers, double fade_layers) {
  Eigen::MatrixXd t(n_layers, n * n);
  for (int j = 0; j < n_layers; ++j) {
    const double w = std::max(0.0, 1.0 - j / fade_layers);
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) {
        const double d = ((c + 0.5) / n + (r + 0.5) / n - 1.0) / 0.15;
        t(j, r * n + c) = 0.05 + 0.01 * (c + 2.0 * r) / n + 2.0 * w * std::exp(-d * d);
      }
    }
  }
  return t;
}

struct Case {
  int depth;
  int n_layers;
  bool allow_wait;
  WaitModel wait;
  double alpha_m;
};

TEST(MultiresolutionPlanner, BruteForceReferenceAgreesWithTheDynamicProgramme) {
  // Checks the test's own reference on instances small enough to enumerate.
  util::Rng rng(5);
  const field::Grid g(4, 0.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    const Eigen::MatrixXd threat = RandomThreat(8, g.size(), rng);
    const WaitModel wait{trial % 2 == 1, 0.02};
    for (bool allow_wait : {true, false}) {
      EXPECT_NEAR(UniformOptimum(g, threat, 0, 10, 0.1, allow_wait, wait),
                  BruteForceOptimum(g, threat, 0, 10, 0.1, allow_wait, wait), kCostTol);
    }
  }
}

TEST(MultiresolutionPlanner, EqualsTheUniformOptimumWhenTheWindowCoversTheWholeGrid) {
  util::Rng rng(17);
  const std::vector<Case> cases = {
      {2, 8, true, {false, 0.01}, 0.1},  {2, 8, false, {false, 0.01}, 0.1},
      {2, 9, true, {true, 0.03}, 0.0},   {3, 18, true, {false, 0.0}, 0.2},
      {3, 18, false, {false, 0.0}, 0.2}, {3, 20, true, {true, 0.02}, 0.05},
  };
  for (const Case& k : cases) {
    const int n = 1 << k.depth;
    const field::Grid g(n, 0.0, 1.0);
    for (int trial = 0; trial < 4; ++trial) {
      const Eigen::MatrixXd threat = RandomThreat(k.n_layers, g.size(), rng);
      const int start = trial % 2 == 0 ? 0 : n - 1;
      const int goal = trial % 2 == 0 ? g.size() - 1 : (n - 1) * n + 1;
      MultiresOptions o;
      o.depth = k.depth;
      o.window = WholeGridWindow(k.depth);
      o.alpha_m = k.alpha_m;
      o.allow_wait = k.allow_wait;
      o.wait = ToWaitCost(k.wait);
      const double opt =
          UniformOptimum(g, threat, start, goal, k.alpha_m, k.allow_wait, k.wait);
      // Re-planning at every step (no bypass) exercises the wait count carried into a search.
      for (bool bypass : {true, false}) {
        for (CellCostScale scale : {CellCostScale::kCellSize, CellCostScale::kSideLength}) {
          o.bypass = bypass;
          MultiresDiagnostics diag;
          const MultiresResult res = PlanMultiresolution(g, threat, start, goal, o, &diag, scale);
          ASSERT_EQ(res.status, PlannerStatus::kExactSolution);
          EXPECT_NEAR(res.cost, opt, kCostTol)
              << "depth " << k.depth << " trial " << trial << " bypass " << bypass;
          EXPECT_EQ(res.vertices.front(), start);
          EXPECT_EQ(res.vertices.back(), goal);
          EXPECT_NEAR(ExecutedCost(g, threat, res.vertices, k.alpha_m, k.wait), res.cost,
                      kCostTol);
          EXPECT_EQ(diag.deadline_overrides, 0);
          EXPECT_EQ(diag.fallback_steps, 0);
          if (!k.allow_wait) {
            for (std::size_t j = 1; j < res.vertices.size(); ++j)
              EXPECT_NE(res.vertices[j], res.vertices[j - 1]);
          }
        }
      }
    }
  }
}

TEST(MultiresolutionPlanner, EqualsTheTimeExpandedDynamicProgrammeWhenTheWindowCoversTheGrid) {
  util::Rng rng(23);
  const int depth = 3, n = 8, n_layers = 24;
  const field::Grid g(n, 0.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    const Eigen::MatrixXd threat = trial < 3 ? RandomThreat(n_layers, g.size(), rng)
                                             : FadingCentreThreat(n, n_layers, 12.0);
    for (bool allow_wait : {true, false}) {
      TimeExpandedProblem p;
      p.grid = &g;
      p.threat = &threat;
      p.start = 0;
      p.goal = g.size() - 1;
      p.alpha_m = 0.05;
      p.wait.alpha_w = 0.01;
      p.allow_wait = allow_wait;
      const TimedPath uniform = PlanTimeExpanded(p, TimedPlanner::kDynamicProgramme);
      ASSERT_EQ(uniform.status, PlannerStatus::kExactSolution);
      MultiresOptions o;
      o.depth = depth;
      o.window = WholeGridWindow(depth);
      o.alpha_m = p.alpha_m;
      o.wait = p.wait;
      o.allow_wait = allow_wait;
      const MultiresResult res = PlanMultiresolution(g, threat, p.start, p.goal, o);
      ASSERT_EQ(res.status, PlannerStatus::kExactSolution);
      EXPECT_NEAR(res.cost, uniform.cost, kCostTol) << "trial " << trial;
    }
  }
}

TEST(MultiresolutionPlanner, BypassExecutesTheSamePathWithFewerSearchesWhenTheVehicleWaits) {
  for (int depth : {4, 5}) {
    for (CellCostScale scale : {CellCostScale::kCellSize, CellCostScale::kSideLength}) {
      for (const WaitModel& wait : {WaitModel{false, 0.005}, WaitModel{true, 0.0005}}) {
        // GIVEN a fading barrier with the default window, where waiting pays.
        const int n = 1 << depth, n_layers = 5 * n;
        const field::Grid g(n, 0.0, 1.0);
        const Eigen::MatrixXd threat = FadingBarrierThreat(n, n_layers, 2.5 * n);
        MultiresOptions o;
        o.depth = depth;
        o.alpha_m = 0.02;
        o.wait = ToWaitCost(wait);
        // WHEN planning with and without the bypass
        o.bypass = true;
        const MultiresResult with = PlanMultiresolution(g, threat, 0, g.size() - 1, o, nullptr,
                                                        scale);
        o.bypass = false;
        const MultiresResult without =
            PlanMultiresolution(g, threat, 0, g.size() - 1, o, nullptr, scale);
        // THEN the vehicle waits, the executed paths agree, and the bypass saved searches.
        ASSERT_EQ(with.status, PlannerStatus::kExactSolution);
        ASSERT_EQ(without.status, PlannerStatus::kExactSolution);
        int waits = 0;
        for (std::size_t j = 1; j < with.vertices.size(); ++j)
          waits += with.vertices[j] == with.vertices[j - 1];
        EXPECT_GT(waits, 0) << "depth " << depth << " duration " << wait.duration
                           << " side " << (scale == CellCostScale::kSideLength);
        EXPECT_EQ(with.vertices, without.vertices) << "depth " << depth;
        EXPECT_NEAR(with.cost, without.cost, kCostTol);
        EXPECT_GE(with.bypassed, waits);
        EXPECT_EQ(without.bypassed, 0);
        EXPECT_EQ(with.searches + with.bypassed, without.searches);
        EXPECT_EQ(without.searches, static_cast<int>(without.vertices.size()) - 1);
      }
    }
  }
}

TEST(MultiresolutionPlanner, ReportedCostIsTheTrueCostOfTheExecutedVertices) {
  util::Rng rng(29);
  const int depth = 5, n = 32, n_layers = 90;
  const field::Grid g(n, 0.0, 1.0);
  for (const WaitModel& wait : {WaitModel{false, 0.01}, WaitModel{true, 0.004}}) {
    const Eigen::MatrixXd threat = RandomThreat(n_layers, g.size(), rng);
    MultiresOptions o;
    o.depth = depth;
    o.alpha_m = 0.1;
    o.wait = ToWaitCost(wait);
    const MultiresResult res = PlanMultiresolution(g, threat, 3, g.size() - 5, o);
    ASSERT_EQ(res.status, PlannerStatus::kExactSolution);
    EXPECT_EQ(res.vertices.front(), 3);
    EXPECT_EQ(res.vertices.back(), g.size() - 5);
    EXPECT_LE(static_cast<int>(res.vertices.size()), n_layers);
    EXPECT_NEAR(ExecutedCost(g, threat, res.vertices, o.alpha_m, wait), res.cost, kCostTol);
    // Never better than the exact uniform optimum.
    EXPECT_GE(res.cost, UniformOptimum(g, threat, 3, g.size() - 5, o.alpha_m, true, wait) -
                            kCostTol);
  }
}

TEST(MultiresolutionPlanner, ReachesTheGoalWhenTheDeadlineIsTight) {
  // GIVEN exactly Manhattan-distance layers: every executed step must make progress.
  util::Rng rng(31);
  const int depth = 4, n = 16;
  const field::Grid g(n, 0.0, 1.0);
  const Eigen::MatrixXd threat = RandomThreat(2 * (n - 1) + 1, g.size(), rng);
  MultiresOptions o;
  o.depth = depth;
  const MultiresResult res = PlanMultiresolution(g, threat, 0, g.size() - 1, o);
  ASSERT_EQ(res.status, PlannerStatus::kExactSolution);
  EXPECT_EQ(static_cast<int>(res.vertices.size()), 2 * (n - 1) + 1);
  EXPECT_EQ(res.vertices.back(), g.size() - 1);
}

TEST(MultiresolutionPlanner, ReportsNoPathInWindowWhenTheGoalIsTooFar) {
  const field::Grid g(8, 0.0, 1.0);
  const Eigen::MatrixXd threat = Eigen::MatrixXd::Constant(10, g.size(), 0.5);
  MultiresOptions o;
  o.depth = 3;
  EXPECT_EQ(PlanMultiresolution(g, threat, 0, g.size() - 1, o).status,
            PlannerStatus::kNoPathInWindow);
}

TEST(MultiresolutionPlanner, RefusesInputsThatDoNotMatchTheDepth) {
  const field::Grid g(8, 0.0, 1.0);
  const Eigen::MatrixXd threat = Eigen::MatrixXd::Constant(20, g.size(), 0.5);
  MultiresOptions o;
  o.depth = 4;
  EXPECT_EQ(PlanMultiresolution(g, threat, 0, 63, o).status, PlannerStatus::kInvalidInput);
  o.depth = 3;
  o.window = {1, 1};
  EXPECT_EQ(PlanMultiresolution(g, threat, 0, 63, o).status, PlannerStatus::kInvalidInput);
  o.window = {};
  Eigen::MatrixXd bad = threat;
  bad(3, 5) = -1.0;
  EXPECT_EQ(PlanMultiresolution(g, bad, 0, 63, o).status, PlannerStatus::kInvalidInput);
  EXPECT_EQ(PlanMultiresolution(g, threat, 0, 64, o).status, PlannerStatus::kInvalidInput);
}

}  // namespace
}  // namespace ipas::planning
