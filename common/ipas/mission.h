// An in-process static mission: a field oracle that holds the truth and measures with seeded
// noise, IPAS as the actor, and a referee that scores each plan against the true optimum.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "ipas/ipas.h"
#include "ipas/problem.h"
#include "planning/graph_search.h"
#include "util/rng.h"

namespace ipas {

// The truth side: theta and the measurement noise stream. Only this object knows theta.
class StaticFieldOracle {
 public:
  StaticFieldOracle(const StaticProblem& problem, Eigen::VectorXd theta, std::uint64_t noise_seed);
  // z = c(x_v) + eta, eta ~ N(0, sigma^2).
  double Measure(int v);
  const Eigen::VectorXd& theta() const { return theta_; }
  const Eigen::VectorXd& c_true() const { return c_true_; }

 private:
  const StaticProblem& problem_;
  Eigen::VectorXd theta_;
  Eigen::VectorXd c_true_;
  util::Rng rng_;
};

struct Score {
  double incurred_cost = 0.0;      // J(v_l) under the truth
  double true_optimal_cost = 0.0;  // J(v*)
  double suboptimality_pct = 0.0;  // 100 (J(v_l) - J(v*)) / J(v*)
};

struct StaticMissionResult {
  IpasResult ipas;
  std::vector<Score> scores;  // one per iteration
  planning::PathResult true_optimum;
  Score final_score;
};

using ScoredObserver = std::function<void(const IterationRecord&, const Score&)>;

// Draws theta_n ~ U(lo, hi) independently (studies: U(0, 10)).
Eigen::VectorXd RandomTheta(int n_p, double lo, double hi, std::uint64_t seed);

// The referee's true optimum: Dijkstra on the floored true costs.
planning::PathResult StaticTrueOptimum(const StaticProblem& problem, const Eigen::VectorXd& c_true);

// The referee's scoring of one path against a precomputed true optimum.
Score ScorePath(const Eigen::VectorXd& c_true, const std::vector<int>& path, double optimum);

}  // namespace ipas
