// `ipas bench planners`: Sec. 6.2 timings and Table 6.1 (see bench_planners.h).
#include "bench_planners.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "field/moving_peaks.h"
#include "planning/multires.h"
#include "planning/no_wait_graph.h"
#include "planning/time_expanded.h"
#include "study_waiting.h"
#include "util/file_write.h"

namespace ipas::study {

namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

double Median(std::vector<double> x) {
  if (x.empty()) return 0.0;
  std::sort(x.begin(), x.end());
  const std::size_t m = x.size() / 2;
  return x.size() % 2 ? x[m] : 0.5 * (x[m - 1] + x[m]);
}

double Max(const std::vector<double>& x) {
  return x.empty() ? 0.0 : *std::max_element(x.begin(), x.end());
}

struct Planner {
  const char* name;
  bool allow_wait;
  planning::TimedPlanner planner;
  bool on_graph = false;  // Dijkstra on G (Sec. 3.3.1) instead of a G x T planner
};

planning::TimedPath RunPlanner(const Planner& pl, const planning::TimeExpandedProblem& p) {
  return pl.on_graph ? planning::PlanNoWaitOnGraph(p) : planning::PlanTimeExpanded(p, pl.planner);
}

const Planner kPlanners[] = {
    {"waiting, dynamic programme (exact)", true, planning::TimedPlanner::kDynamicProgramme},
    {"waiting, A* Manhattan (exact)", true, planning::TimedPlanner::kAStar},
    {"waiting, A* Euclidean (3.3) (exact)", true, planning::TimedPlanner::kAStarEuclidean},
    {"waiting, A* pruned loose (3.9, any neighbour)", true, planning::TimedPlanner::kPrunedLoose},
    {"waiting, A* pruned strict (3.9, every neighbour)", true,
     planning::TimedPlanner::kPrunedStrict},
    {"no-wait, A* Manhattan (exact)", false, planning::TimedPlanner::kAStar},
    {"no-wait, dynamic programme (exact)", false, planning::TimedPlanner::kDynamicProgramme},
    {"no-wait, Dijkstra on G (Sec. 3.3.1, astar_tvc, IPAST's)", false,
     planning::TimedPlanner::kAStar, true},
};

}  // namespace

int RunBenchPlanners(const BenchPlannersOptions& o) {
  const WaitingSettings s;
  const field::Grid grid(s.n_r, s.lo, s.hi);
  const int n_planners = static_cast<int>(std::size(kPlanners));
  std::vector<double> field_ms;
  std::vector<std::vector<double>> plan_ms(n_planners), total_ms(n_planners), expanded(n_planners);
  std::ostringstream csv;  // written to o.csv (when given) at the end
  csv << "field,planner,ms_field,ms_plan,ms_total,expanded,cost\n";
  csv.precision(10);
  auto problem_for = [&](const WaitingInstance& in, const Eigen::MatrixXd& c) {
    planning::TimeExpandedProblem p;
    p.grid = &grid;
    p.threat = &c;
    p.start = grid.Vertex(0, 0);
    p.goal = grid.Vertex(s.n_r - 1, s.n_r - 1);
    p.alpha_m = in.alpha_m;
    p.wait.alpha_w = in.alpha_w;
    return p;
  };
  {
    // Warm-up, untimed: the planners' per-thread workspaces are allocated once, here.
    const WaitingInstance in = DrawWaitingInstance(s, o.seed, 0);
    const Eigen::MatrixXd c = WaitingThreat(s, grid, in);
    planning::TimeExpandedProblem p = problem_for(in, c);
    for (const Planner& pl : kPlanners) {
      p.allow_wait = pl.allow_wait;
      RunPlanner(pl, p);
    }
  }
  int failures = 0;
  for (int i = 0; i < o.fields; ++i) {
    const auto t0 = Clock::now();
    const WaitingInstance in = DrawWaitingInstance(s, o.seed, i);
    const Eigen::MatrixXd c = WaitingThreat(s, grid, in);
    const double f_ms = Ms(t0, Clock::now());
    field_ms.push_back(f_ms);
    planning::TimeExpandedProblem p = problem_for(in, c);
    for (int k = 0; k < n_planners; ++k) {
      p.allow_wait = kPlanners[k].allow_wait;
      const auto a = Clock::now();
      const planning::TimedPath r = RunPlanner(kPlanners[k], p);
      const double ms = Ms(a, Clock::now());
      failures += r.status != planning::PlannerStatus::kExactSolution;
      plan_ms[k].push_back(ms);
      total_ms[k].push_back(f_ms + ms);
      expanded[k].push_back(static_cast<double>(r.expanded));
      csv << i << ",\"" << kPlanners[k].name << "\"," << f_ms << ',' << ms << ',' << f_ms + ms
          << ',' << r.expanded << ',' << r.cost << '\n';
    }
  }
  std::printf(
      "ipas bench planners: %d fields (seed %llu), %d x %d grid, %d layers (%d states), "
      "one thread; time = field evaluation (draw, sample, rescale) + plan\n\n",
      o.fields, static_cast<unsigned long long>(o.seed), s.n_r, s.n_r, s.Layers(grid),
      grid.size() * s.Layers(grid));
  std::printf(
      "| planner | median [ms] | max [ms] | plan only: median [ms] | plan only: max [ms] "
      "| median states expanded |\n|---|---|---|---|---|---|\n");
  std::printf("| field evaluation only | %.2f | %.2f | - | - | - |\n", Median(field_ms),
              Max(field_ms));
  for (int k = 0; k < n_planners; ++k)
    std::printf("| %s | %.2f | %.2f | %.2f | %.2f | %.0f |\n", kPlanners[k].name,
                Median(total_ms[k]), Max(total_ms[k]), Median(plan_ms[k]), Max(plan_ms[k]),
                Median(expanded[k]));
  if (!o.csv.empty()) {
    util::WriteFileAtomically(o.csv, csv.str());
    std::printf("\ncsv: %s\n", o.csv.c_str());
  }
  if (failures) {
    std::fprintf(stderr, "ipas: %d plans found no path\n", failures);
    return 1;
  }
  return 0;
}

namespace {

// The Table 6.1 scenario: three peaks across the anti-diagonal of [0, 1]^2; the centre one's
// weight fades linearly from 1 to 0 over the window (w1 < 0), the table is clamped at >= 0.
Eigen::MatrixXd Table61Threat(const field::Grid& grid, double t_step, int n_layers,
                              double t_final_s) {
  std::vector<field::Peak> peaks(3);
  const Eigen::Vector2d centres[3] = {{0.2, 0.8}, {0.5, 0.5}, {0.8, 0.2}};
  for (int k = 0; k < 3; ++k) {
    peaks[k].mu0 = centres[k];
    peaks[k].sigma0 = {0.12, 0.12};
    peaks[k].w0 = 1.0;
  }
  peaks[1].w1 = -1.0 / t_final_s;
  Eigen::MatrixXd c = field::MovingPeaksField(peaks).Sample(grid, 0.0, t_step, n_layers);
  return c.cwiseMax(0.0);
}

}  // namespace

// Hook for the rows of Table 6.1: uniform resolution through PlanTimeExpanded, multiresolution
// through ipas::planning::PlanMultiresolution (chapter 4).
int RunTable61(const Table61Options& o) {
  struct Cell {
    double cost = 0, ms = 0;
    bool ok = false;
  };
  std::ostringstream csv;  // written to o.csv (when given) at the end
  csv << "depth,n_r,layers,case,cost,ms,expanded,ok\n";
  csv.precision(10);
  std::printf(
      "Table 6.1 (Sec. 6.3): three peaks on [0, 1]^2, the centre one fading to 0 at "
      "t = %g s; speed 1, t_step = delta, alpha_m = %g, alpha_w = %g; start (0, 0), "
      "goal (1, 1); uniform = exact dynamic programme, multires. = "
      "PlanMultiresolution\n\n",
      o.t_final_s, o.alpha_m, o.alpha_w);
  std::printf(
      "| D | | allow wait: uniform | allow wait: multires. | no wait: uniform | "
      "no wait: multires. |\n|---|---|---|---|---|---|\n");
  bool all_ok = true;
  for (int depth : o.depths) {
    const int n_r = 1 << depth;
    const field::Grid grid(n_r, 0.0, 1.0);
    const double t_step = grid.delta();
    const int n_layers = static_cast<int>(std::floor(o.t_final_s / t_step + 1e-9)) + 1;
    const Eigen::MatrixXd c = Table61Threat(grid, t_step, n_layers, o.t_final_s);
    const int start = 0, goal = grid.size() - 1;
    Cell cells[4];
    long expanded[4] = {0, 0, 0, 0};
    for (int wait = 1; wait >= 0; --wait) {
      planning::TimeExpandedProblem p;
      p.grid = &grid;
      p.threat = &c;
      p.start = start;
      p.goal = goal;
      p.alpha_m = o.alpha_m;
      p.wait.alpha_w = o.alpha_w;
      p.allow_wait = wait == 1;
      const int u = wait ? 0 : 2;
      auto a = Clock::now();
      const planning::TimedPath r =
          planning::PlanTimeExpanded(p, planning::TimedPlanner::kDynamicProgramme);
      cells[u] = {r.cost, Ms(a, Clock::now()), r.status == planning::PlannerStatus::kExactSolution};
      expanded[u] = r.expanded;

      planning::MultiresOptions mo;
      mo.depth = depth;
      mo.alpha_m = o.alpha_m;
      mo.wait = p.wait;
      mo.allow_wait = p.allow_wait;
      a = Clock::now();
      const planning::MultiresResult m = planning::PlanMultiresolution(grid, c, start, goal, mo);
      cells[u + 1] = {m.cost, Ms(a, Clock::now()),
                      m.status == planning::PlannerStatus::kExactSolution};
      expanded[u + 1] = m.expanded;
    }
    auto cost = [](const Cell& x) {
      char b[32];
      std::snprintf(b, sizeof b, x.ok ? "%.2f" : "failed", x.cost);
      return std::string(b);
    };
    std::printf("| %d | path cost | %s | %s | %s | %s |\n", depth, cost(cells[0]).c_str(),
                cost(cells[1]).c_str(), cost(cells[2]).c_str(), cost(cells[3]).c_str());
    std::printf("| | calc. time | %.3g s | %.3g s | %.3g s | %.3g s |\n", cells[0].ms / 1e3,
                cells[1].ms / 1e3, cells[2].ms / 1e3, cells[3].ms / 1e3);
    std::fflush(stdout);
    static const char* names[4] = {"wait_uniform", "wait_multires", "nowait_uniform",
                                   "nowait_multires"};
    for (int k = 0; k < 4; ++k) {
      all_ok = all_ok && cells[k].ok;
      csv << depth << ',' << n_r << ',' << n_layers << ',' << names[k] << ',' << cells[k].cost
          << ',' << cells[k].ms << ',' << expanded[k] << ',' << (cells[k].ok ? 1 : 0) << '\n';
    }
  }
  if (!o.csv.empty()) {
    util::WriteFileAtomically(o.csv, csv.str());
    std::printf("\ncsv: %s\n", o.csv.c_str());
  }
  return all_ok ? 0 : 1;
}

}  // namespace ipas::study
