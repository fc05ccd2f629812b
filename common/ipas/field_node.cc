#include "ipas/field_node.h"

#include <Eigen/Cholesky>
#include <utility>

#include "util/check.h"

namespace ipas {

FieldNode::FieldNode(const StaticProblem& problem, const field::DiscreteDynamics& dyn,
                     Eigen::VectorXd theta0, std::uint64_t seed)
    : problem_(problem), a_(dyn.a), rng_(util::MixSeed({seed, 0xF1E1D})) {
  Eigen::LLT<Eigen::MatrixXd> llt(dyn.q);
  IPAS_DEMAND(llt.info() == Eigen::Success);
  q_chol_ = llt.matrixL();
  history_.push_back(std::move(theta0));
  if (problem_.FieldOnGrid(history_.back()).minCoeff() <= 0.0) nonpositive_ticks_.push_back(0);
}

double FieldNode::TrueThreat(int vertex) const {
  return problem_.offset + problem_.h.row(vertex).dot(history_.back());
}

void FieldNode::Advance() {
  Eigen::VectorXd w(a_.rows());
  for (Eigen::Index i = 0; i < w.size(); ++i) w[i] = rng_.Normal();
  history_.push_back(a_ * history_.back() + q_chol_ * w);
  ++tick_;
  if (problem_.FieldOnGrid(history_.back()).minCoeff() <= 0.0) nonpositive_ticks_.push_back(tick_);
}

void FieldNode::AdvanceTo(int tick) {
  while (tick_ < tick) Advance();
}

}  // namespace ipas
