// The sections of kind: ipast (chapter 5): the field's dynamics (5.13)-(5.15), the mission's
// time keys, and the ipast section (the planner and the stop threshold (5.21)). Read and written.
#include <limits>

#include "config/scenario_sections.h"
#include "field/dynamics_check.h"
#include "ipas/options_check.h"

namespace ipas::config {

namespace {
void ParseDynamics(Section& root, Scenario& s) {
  using D = field::DiffusionOptionRanges;
  field::DiffusionOptions& d = s.dynamics;
  Section dyn = root.Child("dynamics");
  d.alpha = dyn.Number("alpha", d.alpha, D::alpha);
  d.q = dyn.Number("q", d.q, D::q);
  if (dyn.Has("alpha_per_basis")) {
    d.alpha_per_basis =
        dyn.NumberList("alpha_per_basis", 0, std::numeric_limits<std::size_t>::max());
    // Empty is the struct's "alpha everywhere"; a written list gives every basis its own.
    if (d.alpha_per_basis.empty()) {
      const std::size_t n_p = static_cast<std::size_t>(s.basis.n_p);
      dyn.Fail("alpha_per_basis", util::EntriesExpected(n_p, n_p, 0));
    }
  }
  d.projection = dyn.Choice("projection", "centres", {"centres", "grid"}) == "grid"
                     ? field::DiffusionProjection::kGrid
                     : field::DiffusionProjection::kCentres;
  RequireValidSoFar(s);
  dyn.Finish();
}

void ParseTime(Section& root, Scenario& s) {
  using R = IpastOptionRanges;
  IpastOptions& o = s.ipast;
  Section tm = root.Child("time");
  o.dt_kf = tm.Number("dt_kf", o.dt_kf, R::dt_kf);
  o.t_final = tm.Number("t_final", o.t_final, R::at_least_a_tick);
  o.dt_m = tm.Number("dt_m", o.dt_m, R::at_least_a_tick);
  o.dt_c = tm.Number("dt_c", o.dt_c, R::maybe_zero);
  o.dt_p = tm.Number("dt_p", o.dt_p, R::maybe_zero);
  o.dt_r = tm.Number("dt_r", o.dt_r, R::maybe_zero);
  o.dt_s = tm.Number("dt_s", o.dt_s, R::at_least_a_tick);
  RequireValidSoFar(s);
  tm.Finish();
}

void ParsePlanner(Section& root, Scenario& s) {
  using R = IpastOptionRanges;
  IpastOptions& o = s.ipast;
  Section ip = root.Child("ipast");
  o.lambda_1 = ip.Number("lambda_1", o.lambda_1, R::lambda_1);
  const std::string planner =
      ip.Choice("planner", o.waiting ? "wait" : (o.nowait_on_graph ? "nowait" : "nowait_expanded"),
                {"nowait", "nowait_expanded", "wait"});
  o.waiting = planner == "wait";
  o.nowait_on_graph = planner != "nowait_expanded";
  o.alpha_m = ip.Number("alpha_m", o.alpha_m, R::alpha_m);
  o.alpha_w = ip.Number("alpha_w", o.alpha_w, R::alpha_w);
  o.update = ip.Choice("update", "tmatrix", {"tmatrix", "full"}) == "full"
                 ? estimation::KalmanUpdate::kFullRow
                 : estimation::KalmanUpdate::kTMatrix;
  o.variance = ip.Choice("variance", "paper", {"paper", "exact"}) == "exact"
                   ? estimation::VarianceMode::kExact
                   : estimation::VarianceMode::kPaper;
  RequireValidSoFar(s);
  ip.Finish();
}
}  // namespace

void ParseTimeVarying(Section& root, Scenario& s) {
  ParseDynamics(root, s);
  ParseTime(root, s);
  ParsePlanner(root, s);
}

void EmitTimeVarying(YAML::Emitter& e, const Scenario& s) {
  const IpastOptions& o = s.ipast;
  e << YAML::Key << "dynamics" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "alpha" << YAML::Value << s.dynamics.alpha;
  e << YAML::Key << "q" << YAML::Value << s.dynamics.q;
  if (!s.dynamics.alpha_per_basis.empty())
    e << YAML::Key << "alpha_per_basis" << YAML::Value << YAML::Flow << s.dynamics.alpha_per_basis;
  e << YAML::Key << "projection" << YAML::Value
    << (s.dynamics.projection == field::DiffusionProjection::kGrid ? "grid" : "centres");
  e << YAML::EndMap;
  e << YAML::Key << "time" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "t_final" << YAML::Value << o.t_final;
  e << YAML::Key << "dt_kf" << YAML::Value << o.dt_kf;
  e << YAML::Key << "dt_m" << YAML::Value << o.dt_m;
  e << YAML::Key << "dt_c" << YAML::Value << o.dt_c;
  e << YAML::Key << "dt_p" << YAML::Value << o.dt_p;
  e << YAML::Key << "dt_r" << YAML::Value << o.dt_r;
  e << YAML::Key << "dt_s" << YAML::Value << o.dt_s;
  e << YAML::EndMap;
  e << YAML::Key << "ipast" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "lambda_1" << YAML::Value << o.lambda_1;
  e << YAML::Key << "planner" << YAML::Value
    << (o.waiting ? "wait" : (o.nowait_on_graph ? "nowait" : "nowait_expanded"));
  e << YAML::Key << "alpha_m" << YAML::Value << o.alpha_m;
  e << YAML::Key << "alpha_w" << YAML::Value << o.alpha_w;
  e << YAML::Key << "update" << YAML::Value
    << (o.update == estimation::KalmanUpdate::kFullRow ? "full" : "tmatrix");
  e << YAML::Key << "variance" << YAML::Value
    << (o.variance == estimation::VarianceMode::kExact ? "exact" : "paper");
  e << YAML::EndMap;
}

}  // namespace ipas::config
