// `ipas study waiting`: Sec. 6.2.1 (see study_waiting.h).
#include "study_waiting.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "planning/no_wait_graph.h"
#include "planning/time_expanded.h"
#include "plot_call.h"
#include "progress.h"
#include "util/file_write.h"
#include "util/rng.h"

#ifndef IPAS_SOURCE_DIR
#define IPAS_SOURCE_DIR "."
#endif

namespace ipas::study {

int WaitingSettings::Layers(const field::Grid& grid) const {
  // The 1e-9 keeps t_final itself when t_final / t_step is an integer up to rounding.
  return static_cast<int>(std::floor(t_final_s / TStep(grid) + 1e-9)) + 1;
}

WaitingInstance DrawWaitingInstance(const WaitingSettings& s, std::uint64_t study_seed, int index) {
  WaitingInstance in;
  in.index = index;
  in.seed = util::MixSeed({study_seed, 0x3A17, static_cast<std::uint64_t>(index)});
  util::Rng rng(in.seed);
  in.alpha_w = s.alpha_w_max * rng.Uniform();
  in.alpha_m = s.alpha_m_max * rng.Uniform();
  in.n_p = s.min_peaks + static_cast<int>(std::lround((s.max_peaks - s.min_peaks) * rng.Uniform()));
  in.field = field::MovingPeaksField::RandomReleasedStudy(in.n_p, s.lo, s.hi, s.t_final_s,
                                                          util::MixSeed({in.seed, 1}));
  in.c_lo = s.c_lo_max * rng.Uniform();
  return in;
}

Eigen::MatrixXd WaitingThreat(const WaitingSettings& s, const field::Grid& grid,
                              const WaitingInstance& instance) {
  Eigen::MatrixXd c = instance.field.Sample(grid, 0.0, s.TStep(grid), s.Layers(grid));
  field::RescaleTo(c, instance.c_lo, 1.0);
  return c;
}

namespace {

using Clock = std::chrono::steady_clock;

// Relative margin by which a cost must exceed another to count as worse: far above rounding,
// far below any real difference in cost.
constexpr double kRelMargin = 1e-9;

double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

struct Row {
  int index = 0;
  std::uint64_t seed = 0;
  int n_p = 0;
  double alpha_w = 0, alpha_m = 0, c_lo = 0, c_mean = 0, dcdt_mean = 0, grad_mean = 0;
  double falling_share = 0;  // share of (v, j) with c(x_v, t_{j+1}) < c(x_v, t_j)
  double j_wait = 0, j_dp = 0, j_nowait = 0, j_nowait_graph = 0, j_strict = 0, j_loose = 0;
  int arrival_wait = 0, arrival_nowait = 0, waits_wait = 0, waits_strict = 0, waits_loose = 0;
  long exp_astar = 0, exp_dp = 0, exp_nowait = 0, exp_strict = 0, exp_loose = 0;
  double ms_field = 0, ms_astar = 0, ms_dp = 0, ms_nowait = 0, ms_nowait_graph = 0, ms_strict = 0,
         ms_loose = 0;
  bool ok = true;
  std::string error;

  // Against the released study's no-wait search (astar_tvc: Dijkstra on G), as the
  // dissertation's share is.
  bool WaitingHelps() const { return j_nowait_graph > j_wait * (1.0 + kRelMargin); }
  double Subopt(double j) const { return 100.0 * (j - j_wait) / j_wait; }
  bool Optimal(double j) const { return j <= j_wait * (1.0 + kRelMargin); }
};

Row RunField(const WaitingSettings& s, const field::Grid& grid, std::uint64_t study_seed,
             int index) {
  Row r;
  const auto t0 = Clock::now();
  const WaitingInstance in = DrawWaitingInstance(s, study_seed, index);
  const Eigen::MatrixXd c = WaitingThreat(s, grid, in);
  r.ms_field = Ms(t0, Clock::now());
  r.index = index;
  r.seed = in.seed;
  r.n_p = in.n_p;
  r.alpha_w = in.alpha_w;
  r.alpha_m = in.alpha_m;
  r.c_lo = in.c_lo;

  // Field characteristics of Fig. 6.12: mean value, mean |dc/dt|, mean |grad c|.
  const int n_layers = static_cast<int>(c.rows()), nr = grid.n_r();
  const double t_step = s.TStep(grid);
  double dcdt = 0.0, grad = 0.0;
  long n_grad = 0, falling = 0;
  for (int v = 0; v < grid.size(); ++v) {
    for (int j = 0; j + 1 < n_layers; ++j) {
      dcdt += std::abs(c(j + 1, v) - c(j, v));
      falling += c(j + 1, v) < c(j, v);
    }
    if (grid.Col(v) + 1 < nr && grid.Row(v) + 1 < nr) {
      for (int j = 0; j < n_layers; ++j) {
        const double gx = c(j, v + 1) - c(j, v), gy = c(j, v + nr) - c(j, v);
        grad += std::sqrt(gx * gx + gy * gy);
      }
      n_grad += n_layers;
    }
  }
  r.c_mean = c.mean();
  r.dcdt_mean = dcdt / (static_cast<double>(grid.size()) * (n_layers - 1) * t_step);
  r.grad_mean = grad / (n_grad * grid.delta());
  r.falling_share =
      static_cast<double>(falling) / (static_cast<double>(grid.size()) * (n_layers - 1));

  planning::TimeExpandedProblem p;
  p.grid = &grid;
  p.threat = &c;
  p.start = grid.Vertex(0, 0);           // (-10, -10)
  p.goal = grid.Vertex(nr - 1, nr - 1);  // (10, 10)
  p.alpha_m = in.alpha_m;
  p.wait.kind = planning::WaitCost::Kind::kConstant;
  p.wait.alpha_w = in.alpha_w;
  auto plan = [&](planning::TimedPlanner planner, double* ms, const char* name) {
    const auto a = Clock::now();
    planning::TimedPath path = planning::PlanTimeExpanded(p, planner);
    *ms = Ms(a, Clock::now());
    if (path.status != planning::PlannerStatus::kExactSolution) {
      r.ok = false;
      r.error += std::string(" ") + name + ": no path";
    }
    return path;
  };
  const planning::TimedPath astar = plan(planning::TimedPlanner::kAStar, &r.ms_astar, "A*");
  const planning::TimedPath dp = plan(planning::TimedPlanner::kDynamicProgramme, &r.ms_dp, "DP");
  const planning::TimedPath loose =
      plan(planning::TimedPlanner::kPrunedLoose, &r.ms_loose, "loose");
  const planning::TimedPath strict =
      plan(planning::TimedPlanner::kPrunedStrict, &r.ms_strict, "strict");
  p.allow_wait = false;
  const planning::TimedPath nowait = plan(planning::TimedPlanner::kAStar, &r.ms_nowait, "no-wait");
  const auto g0 = Clock::now();
  const planning::TimedPath graph = planning::PlanNoWaitOnGraph(p);
  r.ms_nowait_graph = Ms(g0, Clock::now());
  r.j_wait = astar.cost;
  r.j_dp = dp.cost;
  r.j_strict = strict.cost;
  r.j_loose = loose.cost;
  r.j_nowait = nowait.cost;
  r.j_nowait_graph = graph.status == planning::PlannerStatus::kExactSolution
                         ? graph.cost
                         : std::numeric_limits<double>::quiet_NaN();
  r.arrival_wait = astar.arrival_layer;
  r.arrival_nowait = nowait.arrival_layer;
  r.waits_wait = astar.waits;
  r.waits_strict = strict.waits;
  r.waits_loose = loose.waits;
  r.exp_astar = astar.expanded;
  r.exp_dp = dp.expanded;
  r.exp_nowait = nowait.expanded;
  r.exp_strict = strict.expanded;
  r.exp_loose = loose.expanded;
  if (r.ok && std::abs(r.j_dp - r.j_wait) > 1e-9 * std::max(1.0, r.j_dp)) {
    r.ok = false;
    r.error += " A* and the dynamic programme disagree";
  }
  return r;
}

struct Spread {
  double median = 0, p90 = 0, max = 0;
};

// Nearest-rank quantiles.
Spread SpreadOf(std::vector<double> x) {
  Spread s;
  if (x.empty()) return s;
  std::sort(x.begin(), x.end());
  auto q = [&](double p) {
    const std::size_t k = static_cast<std::size_t>(std::ceil(p * x.size()));
    return x[std::min(x.size() - 1, k == 0 ? 0 : k - 1)];
  };
  s.median = q(0.5);
  s.p90 = q(0.9);
  s.max = x.back();
  return s;
}

template <class F>
std::vector<double> Column(const std::vector<Row>& rows, F f) {
  std::vector<double> out;
  out.reserve(rows.size());
  for (const Row& r : rows) out.push_back(f(r));
  return out;
}

std::string Pct(int k, int n) {
  char b[64];
  std::snprintf(b, sizeof b, "%d / %d (%.1f%%)", k, n, n ? 100.0 * k / n : 0.0);
  return b;
}

void WriteCsv(const std::string& path, const std::vector<Row>& rows) {
  std::ostringstream f;
  f << "field,seed,n_p,alpha_w,alpha_m,c_lo,c_mean,dcdt_mean,grad_mean,falling_share,"
       "j_wait,j_dp,j_nowait,j_nowait_graph,j_strict,j_loose,"
       "arrival_wait,arrival_nowait,waits_wait,waits_strict,waits_loose,"
       "exp_astar,exp_dp,exp_nowait,exp_strict,exp_loose,"
       "ms_field,ms_astar,ms_dp,ms_nowait,ms_nowait_graph,ms_strict,ms_loose,"
       "subopt_nowait_pct,subopt_strict_pct,subopt_loose_pct,subopt_nowait_graph_pct,"
       "waiting_helps,ok\n";
  f.precision(12);
  for (const Row& r : rows) {
    f << r.index << ',' << r.seed << ',' << r.n_p << ',' << r.alpha_w << ',' << r.alpha_m << ','
      << r.c_lo << ',' << r.c_mean << ',' << r.dcdt_mean << ',' << r.grad_mean << ','
      << r.falling_share << ',' << r.j_wait << ',' << r.j_dp << ',' << r.j_nowait << ','
      << r.j_nowait_graph << ',' << r.j_strict << ',' << r.j_loose << ',' << r.arrival_wait << ','
      << r.arrival_nowait << ',' << r.waits_wait << ',' << r.waits_strict << ',' << r.waits_loose
      << ',' << r.exp_astar << ',' << r.exp_dp << ',' << r.exp_nowait << ',' << r.exp_strict << ','
      << r.exp_loose << ',' << r.ms_field << ',' << r.ms_astar << ',' << r.ms_dp << ','
      << r.ms_nowait << ',' << r.ms_nowait_graph << ',' << r.ms_strict << ',' << r.ms_loose << ','
      << r.Subopt(r.j_nowait) << ',' << r.Subopt(r.j_strict) << ',' << r.Subopt(r.j_loose) << ','
      << r.Subopt(r.j_nowait_graph) << ',' << (r.WaitingHelps() ? 1 : 0) << ',' << (r.ok ? 1 : 0)
      << '\n';
  }
  util::WriteFileAtomically(path, f.str());
}

std::string Summary(const WaitingStudyOptions& o, const field::Grid& grid,
                    const std::vector<Row>& rows, int threads, double wall_s) {
  const WaitingSettings& s = o.settings;
  const int n = static_cast<int>(rows.size());
  const int n_layers = s.Layers(grid);
  std::vector<Row> helps;
  int over5 = 0, bad = 0, exact_helps = 0, exact_over5 = 0;
  for (const Row& r : rows) {
    bad += !r.ok;
    if (r.WaitingHelps()) helps.push_back(r);
    over5 += r.Subopt(r.j_nowait_graph) > 5.0;
    exact_helps += r.j_nowait > r.j_wait * (1.0 + kRelMargin);
    exact_over5 += r.Subopt(r.j_nowait) > 5.0;
  }
  const int nh = static_cast<int>(helps.size());
  std::ostringstream md;
  char b[512];
  md << "# Sec. 6.2.1 study: waiting vs no-wait on the released study script's fields\n\n";
  std::snprintf(b, sizeof b,
                "%d fields, seed %llu: %d x %d grid on [%g, %g]^2, speed %g, t_step %.6g s, "
                "t_final %g s (%d layers, %d space-time states), N_P = %d + round(%d U), "
                "initial and final peaks drawn alike (weight 1, centre uniform, spread per axis "
                "uniform on +-%g), linear in between, alpha_w = %g U, alpha_m = %g U, field "
                "rescaled to [%g U, 1], start (%g, %g), goal (%g, %g). %d worker threads, %.1f s "
                "wall.\n\n",
                n, static_cast<unsigned long long>(o.seed), s.n_r, s.n_r, s.lo, s.hi, s.speed_mps,
                s.TStep(grid), s.t_final_s, n_layers, grid.size() * n_layers, s.min_peaks,
                s.max_peaks - s.min_peaks, 0.125 * (s.hi - s.lo), s.alpha_w_max, s.alpha_m_max,
                s.c_lo_max, s.lo, s.lo, s.hi, s.hi, threads, wall_s);
  md << b;
  md << "Waiting helps where J_nw > J_w (1 + 1e-9), J_nw the released study's no-wait search "
        "(astar_tvc: Dijkstra on G, each vertex settled once); suboptimality is 100 (J - J_w) / "
        "J_w with J_w the exact waiting optimum (A*, checked against the dynamic programme on "
        "every field).\n\n";
  md << "## Waiting vs no-wait\n\n| quantity | this study | dissertation (2000 fields) |\n"
        "|---|---|---|\n";
  md << "| fields where waiting helps | " << Pct(nh, n) << " | 156 / 2000 (7.8%) |\n";
  const Spread sub_all =
      SpreadOf(Column(rows, [](const Row& r) { return r.Subopt(r.j_nowait_graph); }));
  const Spread sub_help =
      SpreadOf(Column(helps, [](const Row& r) { return r.Subopt(r.j_nowait_graph); }));
  std::snprintf(b, sizeof b,
                "| no-wait suboptimality, all fields: median / p90 / max | %.4g / %.4g / %.4g%% | "
                "max 25%% |\n",
                sub_all.median, sub_all.p90, sub_all.max);
  md << b;
  std::snprintf(b, sizeof b,
                "| no-wait suboptimality where waiting helps: median / p90 / max | %.4g / %.4g / "
                "%.4g%% | - |\n",
                sub_help.median, sub_help.p90, sub_help.max);
  md << b;
  md << "| fields with no-wait suboptimality > 5% | " << Pct(over5, n) << " | < 1% |\n";
  md << "| against the exact no-wait optimum on G x T (may loiter back and forth): fields where "
        "waiting helps / > 5% | "
     << Pct(exact_helps, n) << " / " << Pct(exact_over5, n) << " | - |\n";
  const Spread falling =
      SpreadOf(Column(rows, [](const Row& r) { return 100.0 * r.falling_share; }));
  const Spread mean_c = SpreadOf(Column(rows, [](const Row& r) { return r.c_mean; }));
  const double t_step = s.TStep(grid);
  const Spread step =
      SpreadOf(Column(rows, [t_step](const Row& r) { return r.dcdt_mean * t_step; }));
  std::snprintf(b, sizeof b,
                "| mean field value (rescaled): median / p90 / max | %.3g / %.3g / %.3g | - |\n"
                "| mean change of the threat in one step, mean of abs(c(x, t_{j+1}) - c(x, t_j)): "
                "median / p90 / max | %.3g / %.3g / %.3g | - |\n"
                "| space-time states where the threat falls in the next step: median / p90 / max "
                "| %.3g / %.3g / %.3g%% | - |\n\n",
                mean_c.median, mean_c.p90, mean_c.max, step.median, step.p90, step.max,
                falling.median, falling.p90, falling.max);
  md << b;

  md << "## What the local no-wait pruning (3.9) loses\n\n"
        "| pruning | waiting-helps fields solved optimally | of those > 5% | mean loss | max loss "
        "| fields suboptimal (any) |\n|---|---|---|---|---|---|\n";
  int n_over5 = 0;
  for (const Row& r : helps) n_over5 += r.Subopt(r.j_nowait_graph) > 5.0;
  for (int which = 0; which < 2; ++which) {
    auto j = [which](const Row& r) { return which == 0 ? r.j_loose : r.j_strict; };
    int found = 0, found5 = 0, lost_any = 0;
    double loss_sum = 0, loss_max = 0;
    for (const Row& r : helps) {
      if (r.Optimal(j(r))) {
        ++found;
        found5 += r.Subopt(r.j_nowait_graph) > 5.0;
      }
    }
    for (const Row& r : rows) {
      const double l = r.Subopt(j(r));
      lost_any += !r.Optimal(j(r));
      loss_sum += l;
      loss_max = std::max(loss_max, l);
    }
    md << "| "
       << (which == 0 ? "loose (prunes where (3.9) holds for any neighbour; the study's)"
                      : "strict (prunes where (3.9) holds for every neighbour)")
       << " | "
       << Pct(found, nh) << " | " << Pct(found5, n_over5) << " | ";
    std::snprintf(b, sizeof b, "%.4g%% | %.4g%% | %s |\n", n ? loss_sum / n : 0.0, loss_max,
                  Pct(lost_any, n).c_str());
    md << b;
  }
  md << "\nDissertation (the released code's loose check): 13 of the 156 waiting paths found, "
        "57% of those with > 5% benefit. Loose and strict are the released code's names "
        "(astar_tvc_wait_check.m).\n\n";

  md << "## Nodes expanded and wall time per planner\n\n"
        "| planner | expanded median / p90 / max | time [ms] median / p90 / max |\n"
        "|---|---|---|\n";
  struct Col {
    const char* name;
    double (*exp)(const Row&);
    double (*ms)(const Row&);
  };
  const Col cols[] = {
      {"field: sample + rescale", nullptr, [](const Row& r) { return r.ms_field; }},
      {"waiting, A* (exact)", [](const Row& r) { return double(r.exp_astar); },
       [](const Row& r) { return r.ms_astar; }},
      {"waiting, dynamic programme (exact)", [](const Row& r) { return double(r.exp_dp); },
       [](const Row& r) { return r.ms_dp; }},
      {"waiting, A* pruned loose", [](const Row& r) { return double(r.exp_loose); },
       [](const Row& r) { return r.ms_loose; }},
      {"waiting, A* pruned strict", [](const Row& r) { return double(r.exp_strict); },
       [](const Row& r) { return r.ms_strict; }},
      {"no-wait, A* on G x T (exact)", [](const Row& r) { return double(r.exp_nowait); },
       [](const Row& r) { return r.ms_nowait; }},
      {"no-wait, Dijkstra on G (the released astar_tvc)", nullptr,
       [](const Row& r) { return r.ms_nowait_graph; }},
  };
  for (const Col& c : cols) {
    const Spread t = SpreadOf(Column(rows, c.ms));
    std::string e = "-";
    if (c.exp) {
      const Spread x = SpreadOf(Column(rows, c.exp));
      std::snprintf(b, sizeof b, "%.0f / %.0f / %.0f", x.median, x.p90, x.max);
      e = b;
    }
    std::snprintf(b, sizeof b, "| %s | %s | %.3g / %.3g / %.3g |\n", c.name, e.c_str(), t.median,
                  t.p90, t.max);
    md << b;
  }
  const Spread ratio =
      SpreadOf(Column(rows, [](const Row& r) {
        return r.ms_astar / std::max(r.ms_nowait_graph, 1e-6);
      }));
  std::snprintf(b, sizeof b,
                "\nTime ratio waiting A* / no-wait Dijkstra on G per field: median %.3g, p90 %.3g, "
                "max %.3g "
                "(dissertation: 30-300x, MATLAB Dijkstra).\n",
                ratio.median, ratio.p90, ratio.max);
  md << b;
  if (bad) md << "\n**" << bad << " fields failed an internal check (see the ok column).**\n";
  return md.str();
}

void Plot(const std::string& dir) {
  ipas::cli::RunPlotScript("plot_waiting", "'" + dir + "'");
}

}  // namespace

int RunWaitingStudy(const WaitingStudyOptions& o) {
  const auto t0 = Clock::now();
  const WaitingSettings& s = o.settings;
  const field::Grid grid(s.n_r, s.lo, s.hi);
  std::filesystem::create_directories(o.out_dir);
  std::vector<Row> rows(o.fields);
  std::atomic<int> next{0}, done{0};
  Progress progress("study waiting", o.fields, o.progress);
  auto work = [&] {
    for (int i; (i = next++) < o.fields;) {
      rows[i] = RunField(s, grid, o.seed, i);
      progress.Tick(++done);
    }
  };
  const int nt = o.threads > 0
                     ? o.threads
                     : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  {
    std::vector<std::thread> pool;
    for (int t = 0; t < nt; ++t) pool.emplace_back(work);
    for (auto& t : pool) t.join();
  }
  progress.Finish();
  const double wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  WriteCsv(o.out_dir + "/fields.csv", rows);
  const std::string md = Summary(o, grid, rows, nt, wall_s);
  util::WriteFileAtomically(o.out_dir + "/summary.md", md);
  std::printf("%s", md.c_str());
  int bad = 0;
  for (const Row& r : rows)
    if (!r.ok) {
      if (++bad <= 5) std::fprintf(stderr, "ipas: field %d:%s\n", r.index, r.error.c_str());
    }
  std::printf("study: %s\n", o.out_dir.c_str());
  if (o.plot) Plot(o.out_dir);
  return bad ? 1 : 0;
}

}  // namespace ipas::study
