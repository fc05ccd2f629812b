// The field node: the truth Theta_k of an IPAST mission, advanced by (3.6) from its own noise
// stream, and the true threat a sensor measures. Only the field simulator holds one.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "field/dynamics.h"
#include "ipas/problem.h"
#include "util/rng.h"

namespace ipas {

class FieldNode {
 public:
  FieldNode(const StaticProblem& problem, const field::DiscreteDynamics& dyn, Eigen::VectorXd theta0,
            std::uint64_t seed);
  int tick() const { return tick_; }
  // c(x_v, t_k) at the current tick; what a sensor at v measures before its own noise.
  double TrueThreat(int vertex) const;
  // Theta_{k+1} = A Theta_k + w_k, w_k ~ N(0, Q) from the field's own stream (3.6).
  void Advance();
  void AdvanceTo(int tick);
  const std::vector<Eigen::VectorXd>& history() const { return history_; }
  // Ticks at which c <= 0 somewhere on the grid (the model's positivity assumption broke).
  const std::vector<int>& nonpositive_ticks() const { return nonpositive_ticks_; }

 private:
  const StaticProblem& problem_;
  Eigen::MatrixXd a_;
  Eigen::MatrixXd q_chol_;
  util::Rng rng_;
  int tick_ = 0;
  std::vector<Eigen::VectorXd> history_;  // Theta_k for k = 0..tick_
  std::vector<int> nonpositive_ticks_;
};

}  // namespace ipas
