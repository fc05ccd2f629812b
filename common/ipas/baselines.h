// Information-driven placement baselines of Sec. 6.1.3. They depend only on the
// geometry (design matrix), never on the truth, so each yields a nested order that callers
// cache per N_P and cut at the measurement budget. Pure Eigen.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "estimation/path_variance.h"
#include "ipas/mission.h"
#include "ipas/problem.h"

namespace ipas::baselines {

// Frame potential FP(S) = sum_{i,j in S} <psi_i, psi_j>^2 of the row-normalised rows psi of H.
double FramePotential(const Eigen::MatrixXd& h, const std::vector<int>& rows);

// Ranieri et al. 2014 (FrameSense) greedy removal: starting from every row, repeatedly remove
// argmin_i FP(S \ {i}) (ties: lower index). Returns the rows in removal order; the placement of
// size m is the last m entries (KeepLast).
std::vector<int> FramePotentialRemovalOrder(const Eigen::MatrixXd& h);
std::vector<int> KeepLast(const std::vector<int>& removal_order, int m);

// Greedy minimum MSE without repetition: repeatedly add the row that minimises
// tr[(I/lambda_0 + H_S^T H_S / sigma^2)^-1]. Returns the first max_m rows in the order added.
std::vector<int> GreedyMmseOrder(const Eigen::MatrixXd& h, double sigma, double lambda_0,
                                 int max_m);

// Krause et al. 2008 mutual-information greedy with lazy evaluations, for the linear-Gaussian
// field y_v = Phi_v^T theta + eta (theta ~ N(0, lambda_0 I), eta ~ N(0, sigma^2)):
// delta_y = Var(y | A) / Var(y | V \ (A u {y})). Returns the first max_m rows in order added.
std::vector<int> MutualInfoLazyGreedyOrder(const Eigen::MatrixXd& h, double sigma,
                                           double lambda_0, int max_m);
// The same score evaluated densely from the covariance K = lambda_0 H H^T + sigma^2 I (for tests).
double MutualInfoGainDense(const Eigen::MatrixXd& h, double sigma, double lambda_0,
                           const std::vector<int>& selected, int y);

// m distinct rows out of n_g, uniformly (partial Fisher-Yates).
std::vector<int> RandomWithoutRepetition(int n_g, int m, std::uint64_t seed);

struct PlacementOutcome {
  std::vector<int> path;
  double estimated_cost = 0.0;
  double variance = 0.0;
  double eps1 = 0.0;
  Score score;
};

// One measurement at each placed vertex, every parameter estimated (information form with the
// lambda_0 prior), Dijkstra on the estimate, scored against the truth.
PlacementOutcome EvaluatePlacement(const StaticProblem& problem, const std::vector<int>& placement,
                                   StaticFieldOracle& oracle, double optimum, double lambda_0,
                                   double lambda_1, estimation::VarianceMode mode);

}  // namespace ipas::baselines
