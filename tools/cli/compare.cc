#include "mission/inproc_engine.h"
#include "compare.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

#include <nlohmann/json.hpp>

#include "config/scenario.h"
#include "config/scenario_limits.h"
#include "ipas/ipast.h"
#include "ipas/options_check.h"
#include "plot_call.h"
#include "progress.h"
#include "util/file_write.h"

#ifndef IPAS_SOURCE_DIR
#define IPAS_SOURCE_DIR "."
#endif

namespace ipas::cli {

namespace {

using estimation::EstimationMode;
using estimation::GraphKind;

struct Variant {
  std::string id;  // e.g. icf-ring-L5
  estimation::NetworkOptions network;
};

struct Row {
  Variant v;
  IpastMissionResult r;
  double wall_s = 0.0;
  double mean_rmse = 0.0, mean_nees = 0.0, final_rmse = 0.0, final_nees = 0.0;
  double msgs_per_node = 0.0, bytes_per_node = 0.0;
  double isolated_frac = 0.0;  // node-ticks without a link / node-ticks
};

// The last plan that found a path (a PlanFail record has none): its variance and threshold.
const PlanRecord* LastPath(const IpastMissionResult& r) {
  for (auto it = r.plans.rbegin(); it != r.plans.rend(); ++it)
    if (!it->vertices.empty()) return &*it;
  return nullptr;
}

bool UsesGraph(EstimationMode m) { return m == EstimationMode::kIcf || m == EstimationMode::kKcf; }

std::string VariantId(const estimation::NetworkOptions& n) {
  std::ostringstream s;
  s << estimation::ModeName(n.mode);
  if (!UsesGraph(n.mode)) return s.str();
  s << "-" << estimation::GraphName(n.graph);
  if (n.graph == GraphKind::kDisk) s << "-r" << n.radius;
  if (n.mode == EstimationMode::kIcf) s << "-L" << n.rounds;
  return s.str();
}

std::string Fmt(double x, int prec = 3) {
  if (!std::isfinite(x)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, x);
  return b;
}
std::string Sci(double x) {
  if (!std::isfinite(x)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}
double Num(double x) { return std::isfinite(x) ? x : -1.0; }

std::vector<Variant> Variants(const config::Scenario& sc, const CompareOptions& o) {
  const estimation::NetworkOptions base = sc.ipast.network;
  std::vector<int> rounds = o.rounds.empty() ? std::vector<int>{base.rounds} : o.rounds;
  std::vector<double> radii = o.radii.empty() ? std::vector<double>{base.radius} : o.radii;
  std::vector<GraphKind> graphs;
  if (o.graphs.empty()) {
    graphs.push_back(o.radii.empty() ? base.graph : GraphKind::kDisk);
  } else {
    for (const std::string& g : o.graphs)
      graphs.push_back(g == "ring" ? GraphKind::kRing
                                   : (g == "disk" ? GraphKind::kDisk : GraphKind::kComplete));
  }
  std::vector<Variant> out;
  auto add = [&](estimation::NetworkOptions n) { out.push_back({VariantId(n), n}); };
  estimation::NetworkOptions n = base;
  n.mode = EstimationMode::kCentralized;
  add(n);
  n.mode = EstimationMode::kLocal;
  add(n);
  for (GraphKind g : graphs) {
    const std::vector<double> rs = g == GraphKind::kDisk ? radii : std::vector<double>{base.radius};
    for (double r : rs) {
      n.graph = g;
      n.radius = r;
      n.mode = EstimationMode::kIcf;
      for (int l : rounds) {
        n.rounds = l;
        add(n);
      }
      n.rounds = base.rounds;
      n.mode = EstimationMode::kKcf;
      add(n);
    }
  }
  return out;
}

void Summarise(Row& row) {
  const auto& e = row.r.estimation;
  if (!e.empty()) {
    double s_rmse = 0.0, s_nees = 0.0;
    long isolated = 0;
    for (const EstimationPoint& p : e) {
      s_rmse += p.rmse;
      s_nees += p.nees;
      isolated += p.isolated;
    }
    if (!row.r.node_messages.empty())
      row.isolated_frac = static_cast<double>(isolated) / (e.size() * row.r.node_messages.size());
    row.mean_rmse = s_rmse / e.size();
    row.mean_nees = s_nees / e.size();
    row.final_rmse = e.back().rmse;
    row.final_nees = e.back().nees;
  }
  const auto& m = row.r.node_messages;
  const auto& b = row.r.node_bytes;
  if (!m.empty()) {
    row.msgs_per_node = std::accumulate(m.begin(), m.end(), 0.0) / m.size();
    row.bytes_per_node = std::accumulate(b.begin(), b.end(), 0.0) / b.size();
  }
}

std::string Table(const config::Scenario& sc, const std::vector<Row>& rows) {
  std::ostringstream md;
  md << "| run | mode | graph | L | radius | outcome | plans | iterations | incurred J | "
        "last Var | last eps1 | mean RMSE | mean NEES | msgs/node | kB/node | isolated |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& w : rows) {
    const estimation::NetworkOptions& n = w.v.network;
    const IpastMissionResult& r = w.r;
    const bool acc = !r.plans.empty() && r.plans.back().accepted;
    const bool graph = UsesGraph(n.mode);
    md << "| " << w.v.id << " | " << estimation::ModeName(n.mode) << " | "
       << (graph ? estimation::GraphName(n.graph) : "-") << " | "
       << (n.mode == EstimationMode::kIcf ? std::to_string(n.rounds) : "-") << " | "
       << (graph && n.graph == GraphKind::kDisk ? Fmt(n.radius, 2) : "-") << " | " << r.outcome
       << " | " << r.plans.size() << " | " << (r.plans.empty() ? 0 : r.plans.back().l) << " | "
       << (acc ? Fmt(r.incurred_cost) : "-") << " | "
       << (LastPath(r) ? Sci(LastPath(r)->variance) : "-") << " | "
       << (LastPath(r) ? Sci(LastPath(r)->eps1) : "-") << " | " << Fmt(w.mean_rmse) << " | "
       << Fmt(w.mean_nees, 1) << " | " << Fmt(w.msgs_per_node, 0) << " | "
       << Fmt(w.bytes_per_node / 1000.0, 1) << " | "
       << (UsesGraph(n.mode) ? Fmt(100.0 * w.isolated_frac, 0) + "%" : "-") << " |\n";
  }
  md << "\n" << sc.name << ", seed " << sc.seed << ", N_P = " << sc.basis.n_p << ", N_S = "
     << sc.ipast.n_s << " (+ the actor as node " << sc.ipast.n_s << "), kcf_gain "
     << sc.ipast.network.kcf_gain << ". Mean RMSE / NEES over every tick of the actor's "
     << "estimate against the truth; last Var / eps1: the last path found (5.20), (5.21); "
     << "msgs/node: consensus messages published per node over the mission (one per round, "
     << "however many neighbours receive it); kB: payload bytes (consensus.h); isolated: share of "
     << "node-ticks without any link.\n";
  return md.str();
}

void WriteOutputs(const config::Scenario& sc, const std::vector<Row>& rows, const std::string& dir) {
  std::ostringstream csv;
  csv << "run,mode,graph,rounds,radius,outcome,plans,iterations,incurred_cost,final_variance,"
         "final_eps1,mean_rmse,mean_nees,final_rmse,final_nees,messages_per_node,bytes_per_node,"
         "final_tick,isolated_fraction,wall_s\n";
  csv.precision(12);
  std::ostringstream ts;
  ts << "run,mode,tick,t,rmse,nees,var_current,eps1_current,messages,bytes\n";
  ts.precision(10);
  nlohmann::json runs = nlohmann::json::array();
  for (const Row& w : rows) {
    const estimation::NetworkOptions& n = w.v.network;
    const IpastMissionResult& r = w.r;
    const bool acc = !r.plans.empty() && r.plans.back().accepted;
    const double fvar = LastPath(r) ? LastPath(r)->variance : NAN;
    const double feps = LastPath(r) ? LastPath(r)->eps1 : NAN;
    csv << w.v.id << ',' << estimation::ModeName(n.mode) << ',' << estimation::GraphName(n.graph)
        << ',' << n.rounds << ',' << n.radius << ',' << r.outcome << ',' << r.plans.size() << ','
        << (r.plans.empty() ? 0 : r.plans.back().l) << ',' << (acc ? r.incurred_cost : NAN) << ','
        << fvar << ',' << feps << ',' << w.mean_rmse << ',' << w.mean_nees << ',' << w.final_rmse
        << ',' << w.final_nees << ',' << w.msgs_per_node << ',' << w.bytes_per_node << ','
        << r.final_tick << ',' << w.isolated_frac << ',' << w.wall_s << '\n';
    for (std::size_t k = 0; k < r.estimation.size(); ++k) {
      const EstimationPoint& p = r.estimation[k];
      const IpastTimelinePoint& t = r.timeline[k];
      ts << w.v.id << ',' << estimation::ModeName(n.mode) << ',' << p.tick << ','
         << p.tick * sc.ipast.dt_kf << ',' << p.rmse << ',' << p.nees << ',' << t.var_current
         << ',' << t.eps1_current << ',' << p.messages << ',' << p.bytes << '\n';
    }
    runs.push_back({{"run", w.v.id},
                    {"mode", estimation::ModeName(n.mode)},
                    {"graph", estimation::GraphName(n.graph)},
                    {"rounds", n.rounds},
                    {"radius", n.radius},
                    {"kcf_gain", n.kcf_gain},
                    {"outcome", r.outcome},
                    {"plans", r.plans.size()},
                    {"iterations", r.plans.empty() ? 0 : r.plans.back().l},
                    {"incurred_cost", acc ? Num(r.incurred_cost) : -1.0},
                    {"final_variance", Num(fvar)},
                    {"final_eps1", Num(feps)},
                    {"mean_rmse", w.mean_rmse},
                    {"mean_nees", w.mean_nees},
                    {"node_messages", r.node_messages},
                    {"node_bytes", r.node_bytes},
                    {"final_tick", r.final_tick},
                    {"isolated_fraction", w.isolated_frac},
                    {"wall_s", w.wall_s}});
  }
  util::WriteFileAtomically(dir + "/compare.csv", csv.str());
  util::WriteFileAtomically(dir + "/timeseries.csv", ts.str());
  util::WriteFileAtomically(
      dir + "/compare.json",
      nlohmann::json{{"scenario", sc.name}, {"seed", sc.seed}, {"dt_kf", sc.ipast.dt_kf},
                     {"n_p", sc.basis.n_p}, {"n_s", sc.ipast.n_s}, {"runs", runs}}
              .dump(1) +
          "\n");
  util::WriteFileAtomically(dir + "/scenario.yaml", config::ScenarioToYaml(sc));
}

void Plot(const std::string& dir) {
  RunPlotScript("plot_compare", "'" + dir + "'");
}

}  // namespace

int RunCompare(const CompareOptions& o) {
  const config::Scenario sc = config::LoadScenario(o.scenario_file);
  if (sc.kind != "ipast") {
    std::fprintf(stderr, "ipas: error: compare needs a kind: ipast scenario, %s is kind: %s\n",
                 o.scenario_file.c_str(), sc.kind.c_str());
    return 2;
  }
  for (int l : o.rounds)
    if (l < 1) {
      std::fprintf(stderr, "ipas: error: --rounds: L must be >= 1, got %d\n", l);
      return 2;
    }
  for (double r : o.radii)
    if (!(r > 0.0)) {
      std::fprintf(stderr, "ipas: error: --radius: must be > 0, got %g\n", r);
      return 2;
    }
  for (const std::string& g : o.graphs)
    if (g != "complete" && g != "ring" && g != "disk") {
      std::fprintf(stderr, "ipas: error: --graphs: must be complete, ring or disk, got '%s'\n",
                   g.c_str());
      return 2;
    }
  // Every variant in process; the network modes' filters are the largest (ICF, complete graph).
  config::Scenario largest = sc;
  largest.ipast.network.mode = estimation::EstimationMode::kIcf;
  largest.ipast.network.graph = estimation::GraphKind::kComplete;
  config::RequireRunnableHere(largest, config::WholeMission(largest, true));
  std::filesystem::create_directories(o.out_dir);
  const StaticProblem problem = config::MakeProblem(sc);
  IpastSetup setup;
  setup.problem = &problem;
  setup.dynamics = config::MakeDynamics(sc, problem);
  setup.theta0 = config::TruthTheta(sc);
  setup.seed = sc.seed;

  const std::vector<Variant> variants = Variants(sc, o);
  std::printf("ipas compare %s: N_G=%d N_P=%d N_S=%d seed=%llu, %zu runs (engine inproc)\n",
              sc.name.c_str(), problem.grid.size(), problem.basis.size(), sc.ipast.n_s,
              static_cast<unsigned long long>(sc.seed), variants.size());
  study::Progress progress("compare", variants.size(), o.progress);
  std::vector<Row> rows;
  for (std::size_t i = 0; i < variants.size(); ++i) {
    progress.Tick(i);
    Row row;
    row.v = variants[i];
    IpastOptions opt = sc.ipast;
    opt.network = row.v.network;
    RequireValid(opt);  // the sweep's network options (the flags were checked above)
    const auto t0 = std::chrono::steady_clock::now();
    row.r = mission::RunInProcess(setup, opt);
    row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Summarise(row);
    rows.push_back(std::move(row));
  }
  progress.Tick(variants.size());
  progress.Finish();
  const std::string md = Table(sc, rows);
  util::WriteFileAtomically(o.out_dir + "/compare.md", md);
  WriteOutputs(sc, rows, o.out_dir);
  std::printf("%s", md.c_str());
  std::printf("compare: %s\n", o.out_dir.c_str());
  if (o.plot) Plot(o.out_dir);
  return 0;
}

}  // namespace ipas::cli
