// faults (kind: ipast): the distributed actor's bound on waiting for a tick's reports, the
// launcher's actor and sensor restarts, and the faults injected at chosen ticks. Read and written:
//   faults: {report_timeout: S, actor_restarts: N, sensor_restarts: N,
//            inject: [{sensor: K | process: actor, tick: T, kind: kill|stop, seconds: S}]}
#include <limits>
#include <vector>

#include "config/scenario_check.h"
#include "config/scenario_sections.h"

namespace ipas::config {

namespace {
// One inject item; its ranges are CheckFaults'.
SensorFault ParseFault(Section& item, int n_s, int final_tick) {
  SensorFault x;
  x.process = item.Choice("process", "sensor", {"sensor", "actor"});
  if (x.actor() && item.Has("sensor")) item.Fail("sensor", "is not allowed with process: actor");
  x.sensor_id = x.actor() ? -1 : item.Integer("sensor", 0, FaultRanges::Sensor(n_s));
  x.tick = item.Integer("tick", 1, FaultRanges::Tick(final_tick));
  x.kind = item.Choice("kind", "kill", {"kill", "stop"});
  x.seconds = item.Number("seconds", 0.0, FaultRanges::seconds);
  if (x.kind == "kill" && item.Has("seconds"))
    item.Fail("seconds", "is only allowed with kind: stop");
  return x;
}
}  // namespace

void ParseFaults(Section& root, Scenario& s) {
  const bool has = root.Has("faults");
  Section f = root.Child("faults");  // listed among the known keys even when absent
  if (!has) return;
  s.faults.present = true;
  RequireValidSoFar(s);  // the kind (ipast, so the time keys have passed) and the estimation mode
  const int final_tick = ToTicks(s.ipast).final_tick;
  s.faults.report_timeout =
      f.Number("report_timeout", s.faults.report_timeout, FaultRanges::report_timeout);
  s.faults.actor_restarts = f.Integer("actor_restarts", 0, FaultRanges::actor_restarts);
  s.faults.sensor_restarts = f.Integer("sensor_restarts", 0, FaultRanges::sensor_restarts);
  std::vector<Section> items = f.MapList("inject", std::numeric_limits<std::size_t>::max());
  for (Section& item : items) s.faults.inject.push_back(ParseFault(item, s.ipas.n_s, final_tick));
  RequireValidSoFar(s);
  for (const Section& item : items) item.Finish();
  f.Finish();
}

void EmitFaults(YAML::Emitter& e, const Faults& f) {
  if (!f.present) return;
  e << YAML::Key << "faults" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "report_timeout" << YAML::Value << f.report_timeout;
  if (f.actor_restarts > 0) e << YAML::Key << "actor_restarts" << YAML::Value << f.actor_restarts;
  if (f.sensor_restarts > 0)
    e << YAML::Key << "sensor_restarts" << YAML::Value << f.sensor_restarts;
  e << YAML::Key << "inject" << YAML::Value << YAML::BeginSeq;
  for (const SensorFault& x : f.inject) {
    e << YAML::Flow << YAML::BeginMap;
    if (x.actor()) {
      e << YAML::Key << "process" << YAML::Value << "actor";
    } else {
      e << YAML::Key << "sensor" << YAML::Value << x.sensor_id;
    }
    e << YAML::Key << "tick" << YAML::Value << x.tick << YAML::Key << "kind" << YAML::Value
      << x.kind;
    if (x.kind == "stop") e << YAML::Key << "seconds" << YAML::Value << x.seconds;
    e << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
}

}  // namespace ipas::config
