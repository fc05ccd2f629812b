// ipas_rogue_publisher: a rogue participant (no DDS-Security) that joins a domain and publishes
// malformed or out-of-range samples on the mission's topics (docs/PROTOCOL.md, Sample validation),
// so that a test can run it beside a mission and check that every one is dropped and counted by the
// validators (common/ipas/validate.h) and that the mission's record is unchanged.
//
// Each "kind" is one way a sample can be wrong, with a label. Every --period-ms the tool sends one
// sample of every selected kind (round robin), for --duration seconds; at least one round is
// always sent. At the end it prints one line per kind:
//   kind=report_sensor_id_negative topic=ipas/sensor_report sent=20 failed=0 matched=1 expect=unknown_sensor what="..."
// then a summary line `rogue: K kinds, S samples sent, F failed, U kinds unsent, ...`.
// `expect` is the validator's reason (RejectName) that should refuse the sample; `duplicate`
// marks well-formed samples that only a receiver that remembers what it applied can refuse.
// --json FILE writes the same as one JSON object (for a test to read).
//
// Ticks: "live" ticks (a duplicate, a tick in the past) follow the mission: the tool reads
// ipas/mission_status (TRANSIENT_LOCAL, the actor's tick; nobody waits for readers of it). It
// creates no reader on the topics whose matched readers the processes count (clock, tick-done,
// reports, plans), so it never makes a process start early. Without a mission (empty domain) the
// live tick is the round number.
//
// Writers use the processes' own profiles (ipas_stream_writer), so they match the mission's
// readers; they are in every mission's partition (--mission, default any: "ipas_*"). The enum kinds put values outside the IDL enum into the sample: generated code
// stores enums as 32-bit values and serialises them as such (in a UBSan build the load may be
// reported; the tool is built with -fno-sanitize=enum when the compiler knows the flag).
//
// Exit 0: every selected kind was sent at least once; 1: some kind could not be sent (write()
// refused every sample) or the participant could not be made; 2: bad usage.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "transport/participant.h"
#include "transport/reader.h"
#include "transport/shutdown.h"
#include "transport/writer.h"

namespace tr = ipas::transport;
namespace msg = ipas::msg;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int32_t kHuge = std::numeric_limits<int32_t>::max();

// Stores an integer into an IDL enum member as its 32-bit representation (values outside the
// enum: the point of these kinds).
template <class E>
void PutEnum(E* e, int32_t v) {
  static_assert(sizeof(E) == sizeof(int32_t), "IDL enums are 32-bit");
  std::memcpy(e, &v, sizeof v);
}

// What a kind's sample generator knows.
struct Ctx {
  int n_s = 2;
  int n_g = 400;
  int n_r = 20;
  int n_p = 9;
  int final_tick = 800;
  int live_tick = 0;  // the mission's current tick (mission_status), else the round number
  int round = 0;
};

// The writers, made lazily: only the topics the selected kinds use.
class Writers {
 public:
  explicit Writers(const tr::Participant& p) : part_(p) {}
  tr::Writer<msg::SensorReport>& report() {
    if (!report_) report_ = std::make_unique<tr::Writer<msg::SensorReport>>(
        part_, tr::kSensorReportTopic, tr::kDurableWriterProfile);
    return *report_;
  }
  tr::Writer<msg::ActorTickDone>& done() {
    if (!done_) done_ = std::make_unique<tr::Writer<msg::ActorTickDone>>(
        part_, tr::kActorTickDoneTopic, tr::kDurableWriterProfile);
    return *done_;
  }
  tr::Writer<msg::Plan>& plan() {
    if (!plan_) plan_ = std::make_unique<tr::Writer<msg::Plan>>(
        part_, tr::kPlanTopic, tr::kStreamWriterProfile);
    return *plan_;
  }
  tr::Writer<msg::TruthSample>& truth(int topic_id) {
    auto& w = truth_[topic_id];
    if (!w) w = std::make_unique<tr::Writer<msg::TruthSample>>(
        part_, tr::TruthSampleTopic(topic_id), tr::kStreamWriterProfile);
    return *w;
  }

 private:
  const tr::Participant& part_;
  std::unique_ptr<tr::Writer<msg::SensorReport>> report_;
  std::unique_ptr<tr::Writer<msg::ActorTickDone>> done_;
  std::unique_ptr<tr::Writer<msg::Plan>> plan_;
  std::map<int, std::unique_ptr<tr::Writer<msg::TruthSample>>> truth_;
};

// The result of one send: whether write() took it, and the writer's matched readers.
struct Sent {
  bool ok = false;
  int matched = 0;
};

struct Kind {
  std::string name;
  std::string topic;   // for the output; truth kinds: ipas/truth_sample/<k>
  std::string expect;  // validator reason expected to refuse it (RejectName), or "duplicate"
  std::string what;
  std::function<Sent(const Ctx&, Writers&)> send;
};

// ---- sample builders: a well-formed sample, then each kind breaks one thing ----------------

msg::SensorReport GoodReport(const Ctx& c) {
  msg::SensorReport r;
  r.sensor_id(c.round % std::max(1, c.n_s));
  r.tick(std::max(0, std::min(c.live_tick, c.final_tick)));
  r.state(msg::SENSOR_MEASURING);
  r.vertex(0);
  r.assigned_basis(0);
  r.has_measurement(true);
  r.z(1.0);
  // A sequence number no sensor has used yet, so that the actor refuses the sample for what is
  // wrong with it, not as a duplicate.
  r.seq((1 << 30) + c.round);
  return r;
}

msg::SensorCommand GoodCommand(const Ctx& c) {
  msg::SensorCommand cmd;
  cmd.sensor_id(c.round % std::max(1, c.n_s));
  cmd.target_vertex(0);
  cmd.assigned_basis(0);
  const int t = std::max(0, std::min(c.live_tick, c.final_tick));
  cmd.issued_tick(t);
  cmd.arrive_tick(t + 1);
  return cmd;
}

msg::ActorTickDone DoneWith(const Ctx& c, std::vector<msg::SensorCommand> cmds) {
  msg::ActorTickDone d;
  d.tick(std::max(0, std::min(c.live_tick, c.final_tick)));
  d.commands(std::move(cmds));
  d.done(false);
  d.n_plans(0);
  return d;
}

msg::TruthSample GoodTruth(const Ctx& c, int id) {
  msg::TruthSample t;
  t.sensor_id(id);
  t.tick(std::max(0, std::min(c.live_tick + 1, c.final_tick)));
  t.vertex(0);
  t.measure(true);
  t.c(1.0);
  t.revised(false);
  return t;
}

msg::Plan GoodPlan(const Ctx& c) {
  msg::Plan p;
  p.index(1);
  p.l(0);
  p.tick(std::max(0, std::min(c.live_tick, c.final_tick)));
  p.ready_tick(p.tick());
  std::vector<int32_t> v;
  for (int i = 0; i < std::min(5, c.n_r); ++i) v.push_back(i);  // along the first row
  p.vertices(v);
  p.estimated_cost(1.0);
  p.variance(0.1);
  p.eps1(0.5);
  p.accepted(false);
  p.status(msg::PLAN_EXACT_SOLUTION);
  return p;
}

template <class T>
Sent Send(tr::Writer<T>& w, const T& s) {
  Sent r;
  r.ok = w.Write(s);
  r.matched = w.matched();
  return r;
}

std::vector<Kind> AllKinds() {
  std::vector<Kind> k;
  const std::string rep = tr::kSensorReportTopic, dn = tr::kActorTickDoneTopic,
                    pl = tr::kPlanTopic, tru = std::string(tr::kTruthSampleTopic) + "/<k>";
  auto report = [&](std::string name, std::string expect, std::string what,
                    std::function<void(const Ctx&, msg::SensorReport&)> f) {
    k.push_back({std::move(name), rep, std::move(expect), std::move(what),
                 [f](const Ctx& c, Writers& w) {
                   msg::SensorReport r = GoodReport(c);
                   f(c, r);
                   return Send(w.report(), r);
                 }});
  };
  auto command = [&](std::string name, std::string expect, std::string what,
                     std::function<void(const Ctx&, msg::SensorCommand&)> f) {
    k.push_back({std::move(name), dn, std::move(expect), std::move(what),
                 [f](const Ctx& c, Writers& w) {
                   msg::SensorCommand cmd = GoodCommand(c);
                   f(c, cmd);
                   return Send(w.done(), DoneWith(c, {cmd}));
                 }});
  };
  auto done = [&](std::string name, std::string expect, std::string what,
                  std::function<void(const Ctx&, msg::ActorTickDone&)> f) {
    k.push_back({std::move(name), dn, std::move(expect), std::move(what),
                 [f](const Ctx& c, Writers& w) {
                   msg::ActorTickDone d = DoneWith(c, {});
                   f(c, d);
                   return Send(w.done(), d);
                 }});
  };
  // Truth kinds go to every sensor's topic in turn (topic id = round % N_S).
  auto truth = [&](std::string name, std::string expect, std::string what,
                   std::function<void(const Ctx&, int, msg::TruthSample&)> f) {
    k.push_back({std::move(name), tru, std::move(expect), std::move(what),
                 [f](const Ctx& c, Writers& w) {
                   const int id = c.round % std::max(1, c.n_s);
                   msg::TruthSample t = GoodTruth(c, id);
                   f(c, id, t);
                   return Send(w.truth(id), t);
                 }});
  };
  auto plan = [&](std::string name, std::string expect, std::string what,
                  std::function<void(const Ctx&, msg::Plan&)> f) {
    k.push_back({std::move(name), pl, std::move(expect), std::move(what),
                 [f](const Ctx& c, Writers& w) {
                   msg::Plan p = GoodPlan(c);
                   f(c, p);
                   return Send(w.plan(), p);
                 }});
  };

  // SensorReport (sensor -> actor)
  report("report_sensor_id_negative", "unknown_sensor", "sensor_id -1",
         [](const Ctx&, msg::SensorReport& r) { r.sensor_id(-1); });
  report("report_sensor_id_eq_ns", "unknown_sensor", "sensor_id N_S",
         [](const Ctx& c, msg::SensorReport& r) { r.sensor_id(c.n_s); });
  report("report_sensor_id_huge", "unknown_sensor", "sensor_id 2^31-1",
         [](const Ctx&, msg::SensorReport& r) { r.sensor_id(kHuge); });
  report("report_tick_negative", "negative_tick", "tick -1",
         [](const Ctx&, msg::SensorReport& r) { r.tick(-1); });
  report("report_tick_past", "stale_tick", "tick live - 100 (>= 0 only once the mission is past 100)",
         [](const Ctx& c, msg::SensorReport& r) { r.tick(std::max(0, c.live_tick - 100)); });
  report("report_tick_far_future", "future_tick", "tick final_tick + 100000",
         [](const Ctx& c, msg::SensorReport& r) { r.tick(c.final_tick + 100000); });
  report("report_tick_huge", "future_tick", "tick 2^31-1",
         [](const Ctx&, msg::SensorReport& r) { r.tick(kHuge); });
  report("report_vertex_negative", "vertex_off_grid", "vertex -1",
         [](const Ctx&, msg::SensorReport& r) { r.vertex(-1); });
  report("report_vertex_eq_ng", "vertex_off_grid", "vertex N_G",
         [](const Ctx& c, msg::SensorReport& r) { r.vertex(c.n_g); });
  report("report_z_nan", "non_finite", "z NaN",
         [](const Ctx&, msg::SensorReport& r) { r.z(kNaN); });
  report("report_z_posinf", "non_finite", "z +inf",
         [](const Ctx&, msg::SensorReport& r) { r.z(kInf); });
  report("report_z_neginf", "non_finite", "z -inf",
         [](const Ctx&, msg::SensorReport& r) { r.z(-kInf); });
  report("report_state_out_of_enum", "bad_state", "state 7 (SensorState has 0..3)",
         [](const Ctx&, msg::SensorReport& r) { PutEnum(&r.state(), 7); });
  report("report_state_negative", "bad_state", "state -1",
         [](const Ctx&, msg::SensorReport& r) { PutEnum(&r.state(), -1); });
  report("report_basis_eq_np", "bad_basis", "assigned_basis N_P",
         [](const Ctx& c, msg::SensorReport& r) { r.assigned_basis(c.n_p); });
  report("report_basis_negative", "bad_basis", "assigned_basis -2",
         [](const Ctx&, msg::SensorReport& r) { r.assigned_basis(-2); });
  report("report_measurement_stood_down", "inconsistent",
         "has_measurement from an idle (stood-down) sensor with no basis",
         [](const Ctx&, msg::SensorReport& r) {
           r.state(msg::SENSOR_IDLE);
           r.assigned_basis(-1);
         });
  report("report_measurement_while_moving", "inconsistent", "has_measurement while MOVING",
         [](const Ctx&, msg::SensorReport& r) { r.state(msg::SENSOR_MOVING); });
  report("report_z_without_measurement", "inconsistent", "has_measurement false but z = 3.5",
         [](const Ctx&, msg::SensorReport& r) {
           r.has_measurement(false);
           r.z(3.5);
         });
  report("report_seq_negative", "bad_index", "seq -1",
         [](const Ctx&, msg::SensorReport& r) { r.seq(-1); });
  report("report_duplicate", "duplicate",
         "well-formed report for a real sensor at the live tick with seq 0, which the sensor "
         "already sent (at tick 0)",
         [](const Ctx&, msg::SensorReport& r) { r.seq(0); });

  // ActorTickDone (actor -> field_sim, sensors) and the commands it carries
  command("tickdone_cmd_unknown_sensor", "unknown_sensor", "a command for sensor N_S",
          [](const Ctx& c, msg::SensorCommand& cmd) { cmd.sensor_id(c.n_s); });
  command("tickdone_cmd_sensor_negative", "unknown_sensor", "a command for sensor -1",
          [](const Ctx&, msg::SensorCommand& cmd) { cmd.sensor_id(-1); });
  command("tickdone_cmd_vertex_off_grid", "vertex_off_grid", "target_vertex N_G",
          [](const Ctx& c, msg::SensorCommand& cmd) { cmd.target_vertex(c.n_g); });
  command("tickdone_cmd_vertex_negative", "vertex_off_grid", "target_vertex -2 (not kStandDown = -1)",
          [](const Ctx&, msg::SensorCommand& cmd) { cmd.target_vertex(-2); });
  command("tickdone_cmd_bad_basis", "bad_basis", "assigned_basis N_P",
          [](const Ctx& c, msg::SensorCommand& cmd) { cmd.assigned_basis(c.n_p); });
  command("tickdone_cmd_arrive_before_issued", "arrive_before_issued",
          "arrive_tick = issued_tick - 1 (no NaN anywhere)",
          [](const Ctx& c, msg::SensorCommand& cmd) {
            const int t = std::max(1, std::min(c.live_tick, c.final_tick));
            cmd.issued_tick(t);
            cmd.arrive_tick(t - 1);
          });
  command("tickdone_cmd_arrive_negative", "negative_tick", "arrive_tick -5",
          [](const Ctx&, msg::SensorCommand& cmd) {
            cmd.issued_tick(0);
            cmd.arrive_tick(-5);
          });
  command("tickdone_cmd_issued_future", "future_tick", "issued_tick final_tick + 1000",
          [](const Ctx& c, msg::SensorCommand& cmd) {
            cmd.issued_tick(c.final_tick + 1000);
            cmd.arrive_tick(c.final_tick + 1001);
          });
  done("tickdone_future", "future_tick", "tick-done for tick final_tick + 1000, done = true",
       [](const Ctx& c, msg::ActorTickDone& d) {
         d.tick(c.final_tick + 1000);
         d.done(true);
       });
  done("tickdone_negative_tick", "negative_tick", "tick-done for tick -1",
       [](const Ctx&, msg::ActorTickDone& d) { d.tick(-1); });
  done("tickdone_duplicate", "duplicate",
       "tick-done for the tick before the live one (the actor already sent it), no commands",
       [](const Ctx& c, msg::ActorTickDone& d) { d.tick(std::max(0, c.live_tick - 1)); });
  done("tickdone_n_plans_negative", "bad_index", "n_plans -3",
       [](const Ctx&, msg::ActorTickDone& d) { d.n_plans(-3); });
  done("tickdone_cmds_twice_same_sensor", "inconsistent",
       "two commands for one sensor in one tick-done (sorted by id, each well-formed)",
       [](const Ctx& c, msg::ActorTickDone& d) {
         msg::SensorCommand a = GoodCommand(c), b = GoodCommand(c);
         b.target_vertex(1);
         d.commands({a, b});
       });

  // TruthSample on ipas/truth_sample/<k> (field_sim -> sensor k)
  truth("truth_wrong_sensor", "wrong_sensor", "on sensor k's topic, sensor_id (k + 1) mod N_S",
        [](const Ctx& c, int id, msg::TruthSample& t) {
          t.sensor_id(c.n_s > 1 ? (id + 1) % c.n_s : id + 1);
        });
  truth("truth_unknown_sensor", "unknown_sensor", "sensor_id N_S",
        [](const Ctx& c, int, msg::TruthSample& t) { t.sensor_id(c.n_s); });
  truth("truth_c_nan", "non_finite", "c NaN",
        [](const Ctx&, int, msg::TruthSample& t) { t.c(kNaN); });
  truth("truth_c_inf", "non_finite", "c +inf",
        [](const Ctx&, int, msg::TruthSample& t) { t.c(kInf); });
  truth("truth_future_tick", "future_tick", "tick final_tick + 1000",
        [](const Ctx& c, int, msg::TruthSample& t) { t.tick(c.final_tick + 1000); });
  truth("truth_tick_negative", "negative_tick", "tick -1",
        [](const Ctx&, int, msg::TruthSample& t) { t.tick(-1); });
  truth("truth_vertex_off_grid", "vertex_off_grid", "vertex N_G",
        [](const Ctx& c, int, msg::TruthSample& t) { t.vertex(c.n_g); });
  truth("truth_c_without_measure", "inconsistent", "measure false but c = 2.5",
        [](const Ctx&, int, msg::TruthSample& t) {
          t.measure(false);
          t.c(2.5);
        });

  // Plan (actor -> field_sim, monitors)
  plan("plan_vertex_off_grid", "vertex_off_grid", "a path vertex N_G",
       [](const Ctx& c, msg::Plan& p) { p.vertices().back() = c.n_g; });
  plan("plan_vertex_negative", "vertex_off_grid", "a path vertex -1",
       [](const Ctx&, msg::Plan& p) { p.vertices().back() = -1; });
  plan("plan_not_adjacent", "not_adjacent", "a jump: vertex 0 then N_G - 1",
       [](const Ctx& c, msg::Plan& p) { p.vertices({0, c.n_g - 1}); });
  plan("plan_row_wrap", "not_adjacent", "n_r - 1 then n_r (row wrap, index differs by 1)",
       [](const Ctx& c, msg::Plan& p) { p.vertices({c.n_r - 1, c.n_r}); });
  plan("plan_empty_exact", "empty_path", "PLAN_EXACT_SOLUTION with no vertex",
       [](const Ctx&, msg::Plan& p) { p.vertices({}); });
  plan("plan_path_too_long", "path_too_long", "4 N_G + final_tick + 1000 vertices (back and forth)",
       [](const Ctx& c, msg::Plan& p) {
         std::vector<int32_t> v(static_cast<std::size_t>(4 * c.n_g + c.final_tick + 1000));
         for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<int32_t>(i % 2);
         p.vertices(v);
       });
  plan("plan_cost_nan", "non_finite", "estimated_cost NaN",
       [](const Ctx&, msg::Plan& p) { p.estimated_cost(kNaN); });
  plan("plan_variance_inf", "non_finite", "variance +inf",
       [](const Ctx&, msg::Plan& p) { p.variance(kInf); });
  plan("plan_eps1_nan", "non_finite", "eps1 NaN",
       [](const Ctx&, msg::Plan& p) { p.eps1(kNaN); });
  plan("plan_variance_negative", "negative_variance", "variance -1",
       [](const Ctx&, msg::Plan& p) { p.variance(-1.0); });
  plan("plan_index_zero", "bad_index", "index 0",
       [](const Ctx&, msg::Plan& p) { p.index(0); });
  plan("plan_l_negative", "bad_index", "l -1",
       [](const Ctx&, msg::Plan& p) { p.l(-1); });
  plan("plan_ready_tick_negative", "negative_tick", "ready_tick -1",
       [](const Ctx&, msg::Plan& p) { p.ready_tick(-1); });
  plan("plan_ready_tick_future", "future_tick", "ready_tick final_tick + 1000",
       [](const Ctx& c, msg::Plan& p) { p.ready_tick(c.final_tick + 1000); });
  plan("plan_status_out_of_enum", "bad_state", "status 42 (PlanStatus has 0..3)",
       [](const Ctx&, msg::Plan& p) { PutEnum(&p.status(), 42); });
  return k;
}

std::string Json(const std::string& s) {
  std::string o = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') o += '\\';
    if (ch == '\n') {
      o += "\\n";
      continue;
    }
    o += ch;
  }
  return o + "\"";
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

struct Tally {
  long sent = 0, failed = 0, errors = 0;
  int matched_max = 0;
  std::string error;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ipas_rogue_publisher: publishes malformed and out-of-range samples on the "
               "mission's topics (no DDS-Security)"};
  int domain = 0;
  Ctx ctx;
  double duration = 5.0, wait_match = 0.0;
  int period_ms = 50;
  std::string kinds_opt = "all", json_path, discovery_server, mission = tr::kAnyMission;
  bool list = false;
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, tr::kMaxDomainId));
  app.add_option("--mission", mission, "The mission to attack (its id; default: every mission "
                                       "on the domain)");
  app.add_option("--n-s", ctx.n_s, "The mission's sensors N_S")->check(CLI::Range(1, 100000));
  app.add_option("--n-g", ctx.n_g, "The mission's grid vertices N_G (a square: n_r^2)")
      ->check(CLI::Range(1, 100000000));
  app.add_option("--n-p", ctx.n_p, "The mission's bases N_P")->check(CLI::Range(1, 100000));
  app.add_option("--final-tick", ctx.final_tick, "The mission's last tick (t_final / dt_kf)")
      ->check(CLI::Range(0, 100000000));
  app.add_option("--duration", duration, "Seconds to publish (at least one round is sent)")
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--period-ms", period_ms, "Milliseconds between rounds (one sample per kind)")
      ->check(CLI::Range(1, 60000));
  app.add_option("--kinds", kinds_opt, "all, or a comma-separated list of kind names (--list)");
  app.add_option("--wait-match", wait_match,
                 "Seconds to wait, before sending, for every writer to match a reader (0: none)")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--discovery-server", discovery_server,
                 "ADDR:PORT of a fast-discovery-server -i 0 (default: multicast discovery)");
  app.add_option("--json", json_path, "Also write the counts as one JSON object to this file");
  int replay = 0;
  app.add_option("--replay", replay,
                 "Also replay: every genuine sensor report (with the history a late joiner gets) "
                 "and actor tick-done this tool receives is published again this many times, "
                 "unchanged")
      ->check(CLI::Range(0, 100));
  app.add_flag("--list", list, "Print the kinds and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  ctx.n_r = std::max(1, static_cast<int>(std::lround(std::sqrt(static_cast<double>(ctx.n_g)))));

  const std::vector<Kind> all = AllKinds();
  if (list) {
    for (const Kind& k : all)
      std::printf("%-36s %-22s expect=%-20s %s\n", k.name.c_str(), k.topic.c_str(),
                  k.expect.c_str(), k.what.c_str());
    return 0;
  }
  std::vector<const Kind*> chosen;
  if (kinds_opt == "all") {
    for (const Kind& k : all) chosen.push_back(&k);
  } else {
    std::set<std::string> seen;
    for (const std::string& name : Split(kinds_opt)) {
      auto it = std::find_if(all.begin(), all.end(), [&](const Kind& k) { return k.name == name; });
      if (it == all.end()) {
        std::fprintf(stderr, "ipas_rogue_publisher: unknown kind '%s' (--list shows them)\n",
                     name.c_str());
        return 2;
      }
      if (seen.insert(name).second) chosen.push_back(&*it);
    }
    if (chosen.empty()) {
      std::fprintf(stderr, "ipas_rogue_publisher: --kinds names no kind\n");
      return 2;
    }
  }

  tr::InstallShutdownHandlers();
  std::vector<Tally> tally(chosen.size());
  std::string fatal, live_source = "none";
  int rounds = 0;
  long replayed_reports = 0, replayed_dones = 0;
  std::set<std::pair<int, int>> replay_seen_reports;
  std::set<int> replay_seen_ticks;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    tr::ParticipantOptions po;
    po.domain_id = domain;
    po.mission = mission;
    if (!discovery_server.empty() && !tr::ParseDiscoveryServer(discovery_server, &po)) {
      std::fprintf(stderr, "ipas_rogue_publisher: --discovery-server must be ADDR:PORT, got '%s'\n",
                   discovery_server.c_str());
      return 2;
    }
    tr::Participant part(po);
    Writers writers(part);
    // The live tick: the actor's status. Nobody counts this topic's readers.
    tr::Reader<msg::MissionStatus> status_r(part, tr::kMissionStatusTopic,
                                            tr::kStateReaderProfile);
    // Replay: the genuine samples, taken as any subscriber can, and sent again as they are.
    std::unique_ptr<tr::Reader<msg::SensorReport>> replay_reports;
    std::unique_ptr<tr::Reader<msg::ActorTickDone>> replay_dones;
    if (replay > 0) {
      replay_reports = std::make_unique<tr::Reader<msg::SensorReport>>(
          part, tr::kSensorReportTopic, tr::kDurableReaderProfile);
      replay_dones = std::make_unique<tr::Reader<msg::ActorTickDone>>(
          part, tr::kActorTickDoneTopic, tr::kStreamReaderProfile);
    }
    if (wait_match > 0.0) {
      // Make the chosen kinds' writers now (without sending), then wait for their readers.
      for (std::size_t i = 0; i < chosen.size(); ++i) {
        const std::string& t = chosen[i]->topic;
        try {
          if (t == tr::kSensorReportTopic) writers.report();
          else if (t == tr::kActorTickDoneTopic) writers.done();
          else if (t == tr::kPlanTopic) writers.plan();
          else for (int id = 0; id < ctx.n_s && id < 1024; ++id) writers.truth(id);
        } catch (const std::exception& e) {
          tally[i].error = e.what();
        }
      }
      const auto until = std::chrono::steady_clock::now() +
                         std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(wait_match));
      auto matched_all = [&] {
        bool ok = true;
        for (const Kind* k : chosen) {
          const std::string& t = k->topic;
          if (t == tr::kSensorReportTopic) ok = ok && writers.report().matched() > 0;
          else if (t == tr::kActorTickDoneTopic) ok = ok && writers.done().matched() > 0;
          else if (t == tr::kPlanTopic) ok = ok && writers.plan().matched() > 0;
          else
            for (int id = 0; id < ctx.n_s && id < 1024; ++id)
              ok = ok && writers.truth(id).matched() > 0;
        }
        return ok;
      };
      while (!matched_all() && std::chrono::steady_clock::now() < until && !tr::ShutdownRequested())
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const auto start = std::chrono::steady_clock::now();
    const auto end = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(duration));
    do {
      while (auto st = status_r.Take(std::chrono::milliseconds(0))) {
        if (live_source == "none" || st->tick() > ctx.live_tick) ctx.live_tick = st->tick();
        live_source = "mission_status";
      }
      if (live_source == "none") ctx.live_tick = rounds;
      if (replay > 0) {
        // Our own samples (the kinds above, and the copies we send) come back to our readers
        // too, and the transport's writers do not expose their GUIDs to compare with the
        // sample's writer. So each report
        // (sensor, seq) and each tick-done tick is replayed once, when first seen, and only
        // samples that look genuine: a report with a seq below 2^30 (ours are above), a
        // tick-done in the mission's ticks whose commands are all in range.
        while (auto r = replay_reports->Take(std::chrono::milliseconds(0))) {
          if (r->seq() < 0 || r->seq() >= (1 << 30)) continue;
          if (!replay_seen_reports.insert({r->sensor_id(), r->seq()}).second) continue;
          for (int i = 0; i < replay; ++i) replayed_reports += writers.report().Write(*r) ? 1 : 0;
        }
        while (auto d = replay_dones->Take(std::chrono::milliseconds(0))) {
          if (d->tick() < 0 || d->tick() > ctx.final_tick || d->n_plans() < 0) continue;
          const bool in_range = std::all_of(
              d->commands().begin(), d->commands().end(), [&](const msg::SensorCommand& c) {
                return c.sensor_id() >= 0 && c.sensor_id() < ctx.n_s && c.target_vertex() >= -1 &&
                       c.target_vertex() < ctx.n_g && c.assigned_basis() >= -1 &&
                       c.assigned_basis() < ctx.n_p && c.issued_tick() == d->tick() &&
                       c.arrive_tick() >= c.issued_tick();
              });
          if (!in_range || !replay_seen_ticks.insert(d->tick()).second) continue;
          for (int i = 0; i < replay; ++i) replayed_dones += writers.done().Write(*d) ? 1 : 0;
        }
      }
      ctx.round = rounds;
      for (std::size_t i = 0; i < chosen.size(); ++i) {
        Tally& t = tally[i];
        try {
          const Sent s = chosen[i]->send(ctx, writers);
          if (s.ok) ++t.sent; else ++t.failed;
          t.matched_max = std::max(t.matched_max, s.matched);
        } catch (const std::exception& e) {
          ++t.errors;
          if (t.error.empty()) t.error = e.what();
        } catch (...) {
          ++t.errors;
          if (t.error.empty()) t.error = "unknown exception";
        }
      }
      ++rounds;
      if (tr::ShutdownRequested()) break;
      const auto next = start + std::chrono::milliseconds(static_cast<long>(period_ms) * rounds);
      while (std::chrono::steady_clock::now() < std::min(next, end) && !tr::ShutdownRequested())
        std::this_thread::sleep_for(std::chrono::milliseconds(std::min(period_ms, 10)));
    } while (std::chrono::steady_clock::now() < end && !tr::ShutdownRequested());
    // Writers and the participant go here; reliable samples still unacknowledged are dropped
    // with them (the rogue does not care whether they arrived).
  } catch (const std::exception& e) {
    fatal = e.what();
  } catch (...) {
    fatal = "unknown exception";
  }
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  long total_sent = 0, total_failed = 0;
  int unsent = 0;
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    const Kind& k = *chosen[i];
    const Tally& t = tally[i];
    total_sent += t.sent;
    total_failed += t.failed + t.errors;
    if (t.sent == 0) ++unsent;
    std::printf("kind=%s topic=%s sent=%ld failed=%ld matched=%d expect=%s what=%s%s%s\n",
                k.name.c_str(), k.topic.c_str(), t.sent, t.failed + t.errors, t.matched_max,
                k.expect.c_str(), Json(k.what).c_str(), t.error.empty() ? "" : " error=",
                t.error.empty() ? "" : Json(t.error).c_str());
  }
  std::printf("rogue: %zu kinds, %ld samples sent, %ld failed, %d kinds unsent, %d rounds in "
              "%.2f s, domain %d, live tick from %s (last %d)%s%s\n",
              chosen.size(), total_sent, total_failed, unsent, rounds, secs, domain,
              live_source.c_str(), ctx.live_tick, fatal.empty() ? "" : ", error: ",
              fatal.c_str());
  std::fflush(stdout);
  if (!json_path.empty()) {
    std::ofstream f(json_path);
    f << "{\"domain\": " << domain << ", \"rounds\": " << rounds << ", \"seconds\": " << secs
      << ", \"live_tick_source\": " << Json(live_source) << ", \"error\": " << Json(fatal)
      << ", \"replayed_reports\": " << replayed_reports
      << ", \"replayed_tick_dones\": " << replayed_dones
      << ", \"kinds\": [";
    for (std::size_t i = 0; i < chosen.size(); ++i) {
      const Kind& k = *chosen[i];
      const Tally& t = tally[i];
      f << (i ? ", " : "") << "{\"name\": " << Json(k.name) << ", \"topic\": " << Json(k.topic)
        << ", \"expect\": " << Json(k.expect) << ", \"sent\": " << t.sent
        << ", \"failed\": " << t.failed + t.errors << ", \"matched\": " << t.matched_max
        << ", \"error\": " << Json(t.error) << "}";
    }
    f << "]}\n";
  }
  return (fatal.empty() && unsent == 0) ? 0 : 1;
}
