#include "mission/inproc_engine.h"
#include "study_static.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "field/basis_check.h"
#include "ipas/baselines.h"
#include "ipas/mission.h"
#include "ipas/options_check.h"
#include "progress.h"
#include "util/file_write.h"
#include "util/rng.h"

namespace ipas::study {

namespace {

struct Row {
  std::string method;
  int n_p, n_s, rep;
  int iterations;
  bool converged;
  int measurements;
  double estimated_cost, incurred_cost, true_optimal_cost, suboptimality_pct, variance, eps1;
};

// Geometry-only data shared by every cell with the same N_P.
struct PerNp {
  std::unique_ptr<StaticProblem> problem;
  std::vector<int> fp_order;    // removal order
  std::vector<int> mmse_order;  // addition order
  std::vector<int> mi_order;    // addition order
};

double Fit(int n_s) { return 29.8 * std::exp(-0.23 * n_s) + 9.09 * std::exp(-0.0056 * n_s); }

// IPAS's options in the cells with N_S sensors. The study replans every iteration
// (ReplanRule::kEvery), where lambda_2 (2.14) plays no part; it is kept above lambda_1, as the
// options' check requires, when --lambda-1 reaches its default.
IpasOptions CellOptions(const StaticStudyOptions& o, int n_s) {
  IpasOptions opt;
  opt.n_s = n_s;
  opt.lambda_1 = o.lambda_1;
  opt.max_iterations = o.max_iterations;
  if (!(opt.lambda_2 > opt.lambda_1)) opt.lambda_2 = 2.0 * opt.lambda_1;
  return opt;
}

// The basis of the cells with N_P parameters (the other basis options at their defaults).
field::BasisOptions BasisOf(int n_p) {
  field::BasisOptions bo;
  bo.n_p = n_p;
  return bo;
}

}  // namespace

int RunStaticStudy(const StaticStudyOptions& o) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  std::vector<int> ns = o.n_s;
  if (ns.empty())
    for (int k = 1; k <= 90; ++k) ns.push_back(k);
  // Every cell's options are checked here, before the worker threads, which must not throw.
  for (int n_s : ns) RequireValid(CellOptions(o, n_s));
  for (int np : o.n_p) field::RequireValid(BasisOf(np));
  std::filesystem::create_directories(o.out_dir);

  // Per-N_P geometry and the baselines' nested orders (they never see the truth).
  std::map<int, PerNp> geo;
  for (int np : o.n_p) {
    const field::BasisOptions bo = BasisOf(np);
    field::Grid grid(o.n_r);
    field::BasisSet basis(bo, grid.lo(), grid.hi());
    PerNp g;
    g.problem = std::make_unique<StaticProblem>(grid, basis, 0, grid.size() - 1, 1.0, bo.noise_std);
    geo.emplace(np, std::move(g));
  }
  {
    std::vector<int> keys(o.n_p);
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      for (std::size_t i; (i = next++) < keys.size();) {
        PerNp& g = geo.at(keys[i]);
        const Eigen::MatrixXd& h = g.problem->h;
        g.fp_order = baselines::FramePotentialRemovalOrder(h);
        g.mmse_order = baselines::GreedyMmseOrder(h, g.problem->noise_std, 1000.0, h.rows());
        if (o.with_mutual_info)
          g.mi_order = baselines::MutualInfoLazyGreedyOrder(h, g.problem->noise_std, 1000.0, h.rows());
      }
    };
    const int nt = o.threads > 0 ? o.threads : std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::thread> pool;
    for (int t = 0; t < nt; ++t) pool.emplace_back(work);
    for (auto& t : pool) t.join();
  }
  const double t_geo = std::chrono::duration<double>(Clock::now() - t0).count();

  struct Cell {
    int n_p, n_s;
  };
  std::vector<Cell> cells;
  for (int np : o.n_p)
    for (int s : ns) cells.push_back({np, s});
  // Expensive cells (many parameters, few sensors) first, for an even finish on every core.
  std::stable_sort(cells.begin(), cells.end(), [](const Cell& a, const Cell& b) {
    return a.n_p * 100 / a.n_s > b.n_p * 100 / b.n_s;
  });

  std::vector<std::vector<Row>> results(cells.size());
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  Progress progress("study static", cells.size(), o.progress);
  auto work = [&] {
    for (std::size_t ci; (ci = next++) < cells.size();) {
      const Cell c = cells[ci];
      const PerNp& g = geo.at(c.n_p);
      const StaticProblem& pb = *g.problem;
      std::vector<Row>& out = results[ci];
      const IpasOptions opt = CellOptions(o, c.n_s);
      for (int rep = 0; rep < o.reps; ++rep) {
        // The same 100 fields for every N_S of one N_P (common random numbers).
        const Eigen::VectorXd theta =
            RandomTheta(c.n_p, 0.0, 10.0, util::MixSeed({o.seed, 1, (std::uint64_t)c.n_p, (std::uint64_t)rep}));
        const std::uint64_t noise = util::MixSeed({o.seed, 2, (std::uint64_t)c.n_p,
                                                   (std::uint64_t)c.n_s, (std::uint64_t)rep});
        const StaticMissionResult m = mission::RunInProcess(pb, opt, theta, noise);
        const IterationRecord& last = m.ipas.iterations.back();
        out.push_back({"ipas", c.n_p, c.n_s, rep, (int)m.ipas.iterations.size(), m.ipas.converged,
                       m.ipas.total_measurements, last.estimated_cost, m.final_score.incurred_cost,
                       m.final_score.true_optimal_cost, m.final_score.suboptimality_pct,
                       last.variance, last.eps1});
        const int budget = std::min(m.ipas.total_measurements, pb.grid.size());
        const double optimum = m.final_score.true_optimal_cost;
        auto run_baseline = [&](const std::string& name, int tag, const std::vector<int>& placement) {
          StaticFieldOracle oracle(pb, theta, util::MixSeed({noise, (std::uint64_t)tag}));
          const baselines::PlacementOutcome r = baselines::EvaluatePlacement(
              pb, placement, oracle, optimum, opt.lambda_0, opt.lambda_1, opt.variance);
          out.push_back({name, c.n_p, c.n_s, rep, 1, true, budget, r.estimated_cost,
                         r.score.incurred_cost, optimum, r.score.suboptimality_pct, r.variance,
                         r.eps1});
        };
        run_baseline("frame_potential", 1, baselines::KeepLast(g.fp_order, budget));
        run_baseline("greedy_mmse", 2,
                     std::vector<int>(g.mmse_order.begin(), g.mmse_order.begin() + budget));
        run_baseline("random", 3,
                     baselines::RandomWithoutRepetition(pb.grid.size(), budget,
                                                        util::MixSeed({noise, 99})));
        if (o.with_mutual_info)
          run_baseline("mutual_info", 4,
                       std::vector<int>(g.mi_order.begin(), g.mi_order.begin() + budget));
      }
      progress.Tick(++done);
    }
  };
  const int nt = o.threads > 0 ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  {
    std::vector<std::thread> pool;
    for (int t = 0; t < nt; ++t) pool.emplace_back(work);
    for (auto& t : pool) t.join();
  }
  progress.Finish();
  const double t_all = std::chrono::duration<double>(Clock::now() - t0).count();

  // fields.csv: one row per (method, field).
  {
    std::ostringstream f;
    f << "method,n_p,n_s,rep,iterations,converged,measurements,estimated_cost,incurred_cost,"
         "true_optimal_cost,suboptimality_pct,variance,eps1\n";
    f.precision(10);
    for (const auto& rs : results)
      for (const Row& r : rs)
        f << r.method << ',' << r.n_p << ',' << r.n_s << ',' << r.rep << ',' << r.iterations << ','
          << (r.converged ? 1 : 0) << ',' << r.measurements << ',' << r.estimated_cost << ','
          << r.incurred_cost << ',' << r.true_optimal_cost << ',' << r.suboptimality_pct << ','
          << r.variance << ',' << r.eps1 << '\n';
    util::WriteFileAtomically(o.out_dir + "/fields.csv", f.str());
  }
  // cells.csv: means per (method, N_P, N_S).
  struct Agg {
    int runs = 0, conv = 0;
    double it = 0, meas = 0, sub = 0, sub_max = 0, var = 0, eps1 = 0;
  };
  std::map<std::tuple<std::string, int, int>, Agg> agg;
  for (const auto& rs : results)
    for (const Row& r : rs) {
      Agg& a = agg[{r.method, r.n_p, r.n_s}];
      ++a.runs;
      a.conv += r.converged;
      a.it += r.iterations;
      a.meas += r.measurements;
      a.sub += r.suboptimality_pct;
      a.sub_max = std::max(a.sub_max, r.suboptimality_pct);
      a.var += r.variance;
      a.eps1 += r.eps1;
    }
  {
    std::ostringstream f;
    f << "method,n_p,n_s,runs,mean_iterations,mean_measurements,mean_suboptimality_pct,"
         "max_suboptimality_pct,mean_variance,mean_eps1,converged_share\n";
    f.precision(8);
    for (const auto& [k, a] : agg)
      f << std::get<0>(k) << ',' << std::get<1>(k) << ',' << std::get<2>(k) << ',' << a.runs << ','
        << a.it / a.runs << ',' << a.meas / a.runs << ',' << a.sub / a.runs << ',' << a.sub_max
        << ',' << a.var / a.runs << ',' << a.eps1 / a.runs << ',' << double(a.conv) / a.runs
        << '\n';
    util::WriteFileAtomically(o.out_dir + "/cells.csv", f.str());
  }

  // The fidelity checks against Secs. 6.1.2-6.1.3 (docs/RESULTS.md), written as a markdown table.
  std::vector<std::string> methods = {"frame_potential", "greedy_mmse", "random"};
  if (o.with_mutual_info) methods.push_back("mutual_info");
  // Within kTiePp percentage points counts as a tie: cells where every method is optimal to
  // within the noise of 100 fields.
  constexpr double kTiePp = 0.05;
  int c1_total = 0, c1_ok = 0, c2_total = 0, c2_ok = 0, c2_tie_ok = 0;
  double c2_worst_excess = 0.0;
  double c1_worst = 0.0;
  std::string c1_worst_cell, c2_fail;
  for (const auto& [k, a] : agg) {
    const auto& [m, np, s] = k;
    if (m != "ipas") continue;
    const double sub = a.sub / a.runs;
    if (s >= 2) {
      ++c1_total;
      c1_ok += sub <= 1.0;
      if (sub > c1_worst) {
        c1_worst = sub;
        c1_worst_cell = "N_P=" + std::to_string(np) + ", N_S=" + std::to_string(s);
      }
    }
    if (s <= 30) {
      bool ok = true, tie_ok = true;
      for (const auto& b : methods) {
        const Agg& bb = agg.at({b, np, s});
        c2_worst_excess = std::max(c2_worst_excess, sub - bb.sub / bb.runs);
        if (sub > bb.sub / bb.runs + kTiePp) tie_ok = false;
        if (sub > bb.sub / bb.runs) {
          ok = false;
          if (c2_fail.size() < 400)
            c2_fail += " (N_P=" + std::to_string(np) + ", N_S=" + std::to_string(s) + ", " + b + ")";
        }
      }
      ++c2_total;
      c2_ok += ok;
      c2_tie_ok += tie_ok;
    }
  }
  // Iterations against the fit, averaged over N_P per N_S as Fig. 6.3's fit is.
  int c3_total = 0, c3_ok = 0;
  double c3_worst = 0.0;
  std::ostringstream fit_rows;
  for (int s : ns) {
    double sum = 0.0;
    int cnt = 0;
    for (int np : o.n_p) {
      const Agg& a = agg.at({"ipas", np, s});
      sum += a.it / a.runs;
      ++cnt;
    }
    const double mean = sum / cnt, fit = Fit(s), dev = 100.0 * (mean - fit) / fit;
    if (s >= 5) {
      ++c3_total;
      c3_ok += std::abs(dev) <= 30.0;
      if (std::abs(dev) > std::abs(c3_worst)) c3_worst = dev;
    }
    if (s == 1 || s == 2 || s == 5 || s == 10 || s == 20 || s == 30 || s == 45 || s == 60 ||
        s == 90)
      fit_rows << "| " << s << " | " << mean << " | " << fit << " | " << dev << "% |\n";
  }
  // The same comparison per N_P: the fit is one curve through every N_P's data.
  std::ostringstream per_np;
  for (int np : o.n_p) {
    int tot = 0, ok = 0;
    double worst = 0.0;
    for (int s : ns) {
      if (s < 5) continue;
      const Agg& a = agg.at({"ipas", np, s});
      const double dev = 100.0 * (a.it / a.runs - Fit(s)) / Fit(s);
      ++tot;
      ok += std::abs(dev) <= 30.0;
      if (std::abs(dev) > std::abs(worst)) worst = dev;
    }
    if (tot) per_np << "| " << np << " | " << ok << " / " << tot << " | " << worst << "% |\n";
  }
  char buf[2048];
  std::ostringstream md;
  std::snprintf(buf, sizeof buf,
                "| check | cells passing | result |\n|---|---|---|\n"
                "| IPAS mean suboptimality <= 1%% (N_S >= 2) | %d / %d | worst %.3f%% at %s |\n"
                "| IPAS mean suboptimality <= every baseline (N_S <= 30) | %d / %d | %s |\n"
                "| IPAS mean suboptimality <= every baseline + %.2f pp (N_S <= 30) | %d / %d | "
                "largest excess over a baseline %.4f pp |\n"
                "| mean iterations (over N_P) within +-30%% of the fit (N_S >= 5) | %d / %d | "
                "worst deviation %.1f%% |\n",
                c1_ok, c1_total, c1_worst, c1_worst_cell.empty() ? "-" : c1_worst_cell.c_str(),
                c2_ok, c2_total, c2_fail.empty() ? "all hold" : ("fails:" + c2_fail).c_str(), kTiePp,
                c2_tie_ok, c2_total, c2_worst_excess, c3_ok,
                c3_total, c3_worst);
  md << buf << "\n| N_S | mean iterations | fit 29.8e^(-0.23 N_S)+9.09e^(-0.0056 N_S) | deviation |\n"
     << "|---|---|---|---|\n"
     << fit_rows.str()
     << "\n| N_P | N_S >= 5 cells within +-30% of the fit | worst deviation |\n|---|---|---|\n"
     << per_np.str();
  std::snprintf(buf, sizeof buf,
                "\nfields: %zu x %d methods, cells: %zu, threads: %d, geometry %.2f s, total %.1f s\n",
                cells.size() * o.reps, (int)methods.size() + 1, cells.size(), nt, t_geo, t_all);
  md << buf;
  util::WriteFileAtomically(o.out_dir + "/checks.md", md.str());
  std::printf("%s", md.str().c_str());
  std::printf("wall_s: %.1f\n", t_all);
  return (c1_ok == c1_total && c2_ok == c2_total && c3_ok == c3_total) ? 0 : 1;
}

}  // namespace ipas::study
