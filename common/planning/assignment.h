// Which agent serves which task (sensors to the targets of a reconfiguration): n_tasks <= n_agents,
// each task one agent of its own, the other agents left out. cost(a, t) is agent a's cost to
// serve task t (the distance it would travel). Pure, no allocation beyond the result's and the
// solver's O(n_agents) workspace.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace ipas::planning {

enum class AssignmentRule {
  kIndex,     // task t -> agent t (tasks in order, agents in index order)
  kNearest,   // tasks in order, each takes the cheapest agent still free (ties: lower index)
  kMinTotal,  // the minimum total cost (Hungarian algorithm, exact)
  kMinMax,    // the minimum largest cost (bottleneck, exact); among those, the minimum total
};

const char* AssignmentName(AssignmentRule r);  // "index", "nearest", "min_total", "min_max"

// Per task, its agent (distinct). Requires cost.cols() <= cost.rows() and finite costs >= 0.
std::vector<int> Assign(const Eigen::MatrixXd& cost, AssignmentRule rule);

// The assignment's total and largest cost.
double AssignmentTotal(const Eigen::MatrixXd& cost, const std::vector<int>& task_agent);
double AssignmentMax(const Eigen::MatrixXd& cost, const std::vector<int>& task_agent);

}  // namespace ipas::planning
