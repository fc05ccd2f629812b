// The planning problem of an IPAST plan, for the actor (on its estimate) and the referee (on the
// truth): the same window, costs and planner. Internal to common/ipas/.
#pragma once

#include <Eigen/Core>

#include "ipas/ipast_options.h"
#include "ipas/problem.h"
#include "planning/no_wait_graph.h"
#include "planning/time_expanded.h"

namespace ipas::detail {

inline planning::TimeExpandedProblem PlanningProblem(const StaticProblem& pb, const Eigen::MatrixXd& threat,
                                              const IpastOptions& o) {
  planning::TimeExpandedProblem tp;
  tp.grid = &pb.grid;
  tp.threat = &threat;
  tp.start = pb.start;
  tp.goal = pb.goal;
  tp.alpha_m = o.alpha_m;
  tp.wait.kind = planning::WaitCost::Kind::kConstant;
  tp.wait.alpha_w = o.alpha_w;
  tp.allow_wait = o.waiting;
  return tp;
}

// Waiting: exact A* on G x T (ch. 3). No-wait: Dijkstra on G with time-dependent costs
// (Sec. 3.3.1, as chapter 5 plans), or the exact no-wait optimum on G x T.
inline planning::TimedPath PlanFor(const planning::TimeExpandedProblem& tp, const IpastOptions& o) {
  if (!o.waiting && o.nowait_on_graph) return planning::PlanNoWaitOnGraph(tp);
  return planning::PlanTimeExpanded(tp, planning::TimedPlanner::kAStar);
}

inline int LayersInWindow(int from_tick, const IpastTicks& t) {
  return from_tick > t.final_tick ? 0 : (t.final_tick - from_tick) / t.s + 1;
}

}  // namespace ipas::detail
