#include "planning/assignment.h"

#include <algorithm>
#include <limits>

#include "util/check.h"

namespace ipas::planning {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The Hungarian algorithm with potentials (Kuhn-Munkres, O(n^2 m)) on the n x m matrix c
// (n = tasks <= m = agents, rows = tasks): per task its agent, of minimum total cost. Entries of
// +inf are edges that may not be used; the caller guarantees a finite assignment exists.
std::vector<int> Hungarian(const Eigen::MatrixXd& c) {
  const int n = static_cast<int>(c.rows()), m = static_cast<int>(c.cols());
  // 1-based as in the textbook formulation; column 0 is the virtual start.
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0), minv(m + 1);
  std::vector<int> p(m + 1, 0), way(m + 1, 0);
  std::vector<char> used(m + 1);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), kInf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[j0] = 1;
      const int i0 = p[j0];
      double delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = c(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      IPAS_DEMAND(j1 != 0 && delta < kInf);  // a finite assignment exists
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> task_agent(n, -1);
  for (int j = 1; j <= m; ++j)
    if (p[j] != 0) task_agent[p[j] - 1] = j - 1;
  return task_agent;
}

// Whether every task can have an agent of its own through edges of cost <= t (Kuhn's augmenting
// paths).
bool PerfectWithin(const Eigen::MatrixXd& cost, double t) {
  const int agents = static_cast<int>(cost.rows()), tasks = static_cast<int>(cost.cols());
  std::vector<int> agent_task(agents, -1);
  std::vector<char> seen;
  // Depth-first augmenting path from task k (recursion depth <= tasks).
  auto augment = [&](auto&& self, int k) -> bool {
    for (int a = 0; a < agents; ++a) {
      if (cost(a, k) > t || seen[a]) continue;
      seen[a] = 1;
      if (agent_task[a] < 0 || self(self, agent_task[a])) {
        agent_task[a] = k;
        return true;
      }
    }
    return false;
  };
  for (int k = 0; k < tasks; ++k) {
    seen.assign(agents, 0);
    if (!augment(augment, k)) return false;
  }
  return true;
}

}  // namespace

const char* AssignmentName(AssignmentRule r) {
  switch (r) {
    case AssignmentRule::kIndex: return "index";
    case AssignmentRule::kNearest: return "nearest";
    case AssignmentRule::kMinTotal: return "min_total";
    case AssignmentRule::kMinMax: return "min_max";
  }
  return "?";
}

std::vector<int> Assign(const Eigen::MatrixXd& cost, AssignmentRule rule) {
  const int agents = static_cast<int>(cost.rows()), tasks = static_cast<int>(cost.cols());
  IPAS_DEMAND(tasks <= agents);
  IPAS_DEMAND(cost.allFinite() && (cost.size() == 0 || cost.minCoeff() >= 0.0));
  std::vector<int> task_agent(tasks);
  switch (rule) {
    case AssignmentRule::kIndex:
      for (int t = 0; t < tasks; ++t) task_agent[t] = t;
      return task_agent;
    case AssignmentRule::kNearest: {
      std::vector<char> taken(agents, 0);
      for (int t = 0; t < tasks; ++t) {
        int best = -1;
        for (int a = 0; a < agents; ++a)
          if (!taken[a] && (best < 0 || cost(a, t) < cost(best, t))) best = a;
        taken[best] = 1;
        task_agent[t] = best;
      }
      return task_agent;
    }
    case AssignmentRule::kMinTotal:
      return tasks == 0 ? task_agent : Hungarian(cost.transpose());
    case AssignmentRule::kMinMax: {
      if (tasks == 0) return task_agent;
      // The smallest bottleneck is one of the costs: the least c with a perfect matching of the
      // tasks through edges <= c (binary search over the sorted costs), then the minimum total
      // among the assignments within it.
      std::vector<double> values(cost.data(), cost.data() + cost.size());
      std::sort(values.begin(), values.end());
      values.erase(std::unique(values.begin(), values.end()), values.end());
      std::size_t lo = 0, hi = values.size() - 1;
      while (lo < hi) {
        const std::size_t mid = (lo + hi) / 2;
        if (PerfectWithin(cost, values[mid])) hi = mid;
        else lo = mid + 1;
      }
      const double bound = values[lo];
      const Eigen::MatrixXd within = (cost.array() <= bound).select(cost, kInf);
      return Hungarian(within.transpose());
    }
  }
  return task_agent;
}

double AssignmentTotal(const Eigen::MatrixXd& cost, const std::vector<int>& task_agent) {
  double s = 0.0;
  for (std::size_t t = 0; t < task_agent.size(); ++t) s += cost(task_agent[t], static_cast<int>(t));
  return s;
}

double AssignmentMax(const Eigen::MatrixXd& cost, const std::vector<int>& task_agent) {
  double s = 0.0;
  for (std::size_t t = 0; t < task_agent.size(); ++t)
    s = std::max(s, cost(task_agent[t], static_cast<int>(t)));
  return s;
}

}  // namespace ipas::planning
