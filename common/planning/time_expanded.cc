// Planners on the time-expanded graph G x T (chapter 3): the waiting-cost policies, the (3.2)
// cost of a given path, and PlanTimeExpanded, which validates a problem into the per-thread
// workspace and hands it to one planner (time_expanded_dp.cc, time_expanded_astar.cc,
// time_expanded_durations.cc).
#include "planning/time_expanded.h"

#include <cmath>
#include <cstddef>
#include <limits>

#include "planning/time_expanded_internal.h"

namespace ipas::planning {

double WaitCost::Cost(int vertex, int layer, int waited) const {
  switch (kind) {
    case Kind::kConstant:
      return alpha_w;
    case Kind::kLocation:
      return per_vertex[vertex];
    case Kind::kTime:
      return per_layer[static_cast<std::size_t>(layer)];
    case Kind::kDuration: {
      const double tau = waited;
      switch (shape) {
        case Shape::kLinear:
          return alpha_w * tau;
        case Shape::kConcave:
          return alpha_w * std::sqrt(tau);
        case Shape::kConvex:
          return alpha_w * tau * tau;
      }
      break;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

namespace {

using time_expanded_detail::AStar;
using time_expanded_detail::AStarDuration;
using time_expanded_detail::DynamicProgramme;
using time_expanded_detail::DynamicProgrammeDuration;
using time_expanded_detail::FillHeuristic;
using time_expanded_detail::Heuristic;
using time_expanded_detail::kInf;
using time_expanded_detail::Prepare;
using time_expanded_detail::Prune;
using time_expanded_detail::Setup;
using time_expanded_detail::Workspace;

Workspace& Scratch() {
  thread_local Workspace ws;
  return ws;
}

TimedPath Trivial(const Setup& s) {
  TimedPath r;
  r.status = PlannerStatus::kExactSolution;
  r.vertices = {s.start};
  r.arrival_layer = 0;
  r.expanded = 1;
  return r;
}

}  // namespace

double TimedPathCost(const TimeExpandedProblem& problem, const std::vector<int>& vertices) {
  // Not a path of G x T (no grid or threat, a jump, a vertex off the grid, more positions than
  // layers): infinite cost.
  if (problem.grid == nullptr || problem.threat == nullptr || vertices.empty()) return kInf;
  const field::Grid& grid = *problem.grid;
  const Eigen::MatrixXd& threat = *problem.threat;
  if (static_cast<Eigen::Index>(vertices.size()) > threat.rows() || threat.cols() != grid.size())
    return kInf;
  for (int v : vertices)
    if (v < 0 || v >= grid.size()) return kInf;
  double cost = 0.0;
  int waited = 0;
  for (std::size_t j = 1; j < vertices.size(); ++j) {
    const int u = vertices[j - 1], v = vertices[j];
    const int layer = static_cast<int>(j);
    if (u == v) {
      ++waited;
      cost += threat(layer, v) + problem.wait.Cost(v, layer, waited);  // (3.2), waiting
    } else if (grid.ManhattanSteps(u, v) == 1) {
      waited = 0;
      cost += threat(layer, v) + problem.alpha_m;  // (3.2), moving
    } else {
      return kInf;
    }
  }
  return cost;
}

TimedPath PlanTimeExpanded(const TimeExpandedProblem& problem, TimedPlanner planner) {
  Workspace& ws = Scratch();
  Setup s;
  if (!Prepare(problem, ws, &s)) return TimedPath();
  if (s.start == s.goal) return Trivial(s);
  const bool duration = s.allow_wait && s.wait->kind == WaitCost::Kind::kDuration;
  TimedPath r;
  switch (planner) {
    case TimedPlanner::kDynamicProgramme:
      r = duration ? DynamicProgrammeDuration(s, ws) : DynamicProgramme(s, ws);
      break;
    case TimedPlanner::kAStar:
    case TimedPlanner::kAStarEuclidean:
    case TimedPlanner::kPrunedStrict:
    case TimedPlanner::kPrunedLoose: {
      FillHeuristic(
          s, *problem.grid,
          planner == TimedPlanner::kAStarEuclidean ? Heuristic::kEuclidean : Heuristic::kManhattan,
          ws);
      const Prune prune = planner == TimedPlanner::kPrunedStrict  ? Prune::kStrict
                          : planner == TimedPlanner::kPrunedLoose ? Prune::kLoose
                                                                  : Prune::kNone;
      r = duration ? AStarDuration(s, ws, prune) : AStar(s, ws, prune);
      break;
    }
    default:
      break;
  }
  ws.ReleaseIfLarge();
  return r;
}

}  // namespace ipas::planning
