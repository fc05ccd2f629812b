#include "study_ipast.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <vector>

#include "config/scenario.h"
#include "plot_call.h"
#include "run_ipast.h"
#include "util/file_write.h"

namespace ipas::cli {

namespace {
std::string Fmt(double x, int prec = 3) {
  if (!std::isfinite(x)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, x);
  return b;
}
std::string Sci(double x) {
  char b[64];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}
}  // namespace

int RunIpastStudy(const std::string& configs_dir, const std::string& out_dir, bool plot) {
  std::filesystem::create_directories(out_dir);
  const std::vector<std::string> names = {"ipast_illustrative", "ipast_doors", "ipast_doors_nowait",
                                          "ipast_long_ns10",    "ipast_long_ns25",
                                          "ipast_long_fastplan"};
  std::map<std::string, IpastMissionResult> res;
  std::map<std::string, config::Scenario> scs;
  for (const std::string& n : names) {
    const config::Scenario sc = config::LoadScenario(configs_dir + "/" + n + ".yaml");
    const std::string dir = out_dir + "/" + n;
    std::printf("== %s\n", n.c_str());
    RunIpastScenario(sc, dir, true, &res[n]);
    scs[n] = sc;
    if (plot) Plot("run", dir);
  }
  std::ostringstream md;
  md << "| scenario | outcome | plans | l | accepted at t (s) | arrival t (s) | final Var | final eps1 | "
        "Var[J|P_inf] | incurred J | J* wait from 0 | J* no-wait from 0 | J* from accepted start |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const std::string& n : names) {
    const IpastMissionResult& r = res[n];
    const double dt = scs[n].ipast.dt_kf;
    const bool acc = !r.plans.empty() && r.plans.back().accepted;
    md << "| " << n << " | " << r.outcome << " | " << r.plans.size() << " | "
       << (r.plans.empty() ? 0 : r.plans.back().l) << " | "
       << (acc ? Fmt(r.plans.back().ready_tick * dt, 2) : "-") << " | "
       << (r.arrival_tick >= 0 ? Fmt(r.arrival_tick * dt, 2) : "-") << " | "
       << (acc ? Sci(r.plans.back().variance) : "-") << " | "
       << (acc ? Sci(r.plans.back().eps1) : "-") << " | " << Sci(r.final_var_p_inf) << " | "
       << (acc ? Fmt(r.incurred_cost) : "-") << " | " << Fmt(r.true_optimal_wait_from_0) << " | "
       << Fmt(r.true_optimal_nowait_from_0) << " | "
       << (acc ? Fmt(r.plan_true_optimum.back()) : "-") << " |\n";
  }
  const IpastMissionResult& w = res["ipast_doors"];
  const IpastMissionResult& nw = res["ipast_doors_nowait"];
  md << "\nTable 6.2 (doors): path cost\n\n| | waiting | non-waiting |\n|---|---|---|\n"
     << "| true (from t = 0) | " << Fmt(w.true_optimal_wait_from_0) << " | "
     << Fmt(w.true_optimal_nowait_from_0) << " |\n"
     << "| IPAST (incurred) | " << Fmt(w.incurred_cost) << " | " << Fmt(nw.incurred_cost)
     << " |\n";
  const IpastMissionResult& ill = res["ipast_illustrative"];
  const bool ill_ok = ill.outcome == "arrived" && ill.plans.back().variance <= ill.plans.back().eps1 &&
                      ill.incurred_cost - ill.plan_true_optimum.back() <= 3.0 * std::sqrt(ill.plans.back().eps1);
  const bool doors_ok = w.outcome == "arrived" && nw.outcome == "arrived" &&
                        w.incurred_cost <= nw.incurred_cost;
  md << "\nchecks: illustrative ends with Var <= eps1 and J - J* <= 3 sqrt(eps1): "
     << (ill_ok ? "yes" : "NO") << "; doors waiting IPAST <= no-wait IPAST: "
     << (doors_ok ? "yes" : "NO") << "\n";
  util::WriteFileAtomically(out_dir + "/summary.md", md.str());
  std::printf("%s", md.str().c_str());
  std::printf("study: %s\n", out_dir.c_str());
  return ill_ok && doors_ok ? 0 : 1;
}

}  // namespace ipas::cli
