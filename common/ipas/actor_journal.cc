#include "ipas/actor_journal.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ipas {

namespace {

using json = nlohmann::json;

class Fnv {
 public:
  void Bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h_ ^= b[i];
      h_ *= 1099511628211ULL;
    }
  }
  template <class T>
  void Value(const T& v) {
    Bytes(&v, sizeof v);
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 1469598103934665603ULL;
};

json CommandToJson(const SensorCommand& c) {
  return json::array({c.sensor_id, c.target_vertex, c.assigned_basis, c.arrive_tick, c.issued_tick});
}
SensorCommand CommandFromJson(const json& j) {
  SensorCommand c;
  c.sensor_id = j.at(0).get<int>();
  c.target_vertex = j.at(1).get<int>();
  c.assigned_basis = j.at(2).get<int>();
  c.arrive_tick = j.at(3).get<int>();
  c.issued_tick = j.at(4).get<int>();
  return c;
}

// Reports as arrays; doubles are written with 17 significant digits, so z comes back bit for bit.
json ReportToJson(const SensorReport& r) {
  return json::array({r.sensor_id, r.seq, r.tick, static_cast<int>(r.state), r.vertex,
                      r.assigned_basis, r.has_measurement, r.z, r.incarnation});
}
SensorReport ReportFromJson(const json& j) {
  SensorReport r;
  r.sensor_id = j.at(0).get<int>();
  r.seq = j.at(1).get<int>();
  r.tick = j.at(2).get<int>();
  const int state = j.at(3).get<int>();
  if (state < 0 || state > static_cast<int>(SensorState::kFailed))
    throw std::runtime_error("a report with state " + std::to_string(state));
  r.state = static_cast<SensorState>(state);
  r.vertex = j.at(4).get<int>();
  r.assigned_basis = j.at(5).get<int>();
  r.has_measurement = j.at(6).get<bool>();
  r.z = j.at(7).get<double>();
  r.incarnation = j.at(8).get<int>();
  return r;
}

std::string Hex(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}
std::uint64_t FromHex(const std::string& s) {
  if (s.size() != 16 || s.find_first_not_of("0123456789abcdef") != std::string::npos)
    throw std::runtime_error("a digest that is not 16 hex digits: '" + s + "'");
  return std::stoull(s, nullptr, 16);
}

json HeaderToJson(const JournalHeader& h) {
  return json{{"type", "header"}, {"scenario", h.scenario}, {"seed", h.seed}, {"n_s", h.n_s},
              {"n_p", h.n_p}, {"final_tick", h.final_tick}};
}
JournalHeader HeaderFromJson(const json& j) {
  JournalHeader h;
  h.scenario = j.at("scenario").get<std::string>();
  h.seed = j.at("seed").get<std::uint64_t>();
  h.n_s = j.at("n_s").get<int>();
  h.n_p = j.at("n_p").get<int>();
  h.final_tick = j.at("final_tick").get<int>();
  return h;
}

std::string JournalPath(const std::string& dir) { return dir + "/journal.jsonl"; }
std::string StatePath(const std::string& dir) { return dir + "/state.json"; }

}  // namespace

ActorCheckpoint SnapshotActor(const ActorNode& actor, int tick, const ActorStep& step,
                              const ReportLedger& ledger) {
  ActorCheckpoint c;
  c.tick = tick;
  c.l = actor.l();
  c.plan_final = actor.plan_final();
  c.plan_fail = actor.plan_fail();
  c.position = actor.position();
  c.n_plans = static_cast<int>(actor.plans().size());
  c.measurements_applied = actor.measurements_applied();
  c.dropped_reports = actor.dropped_reports();
  c.theta = actor.filter().theta();
  c.covariance = actor.filter().covariance();
  c.commands = step.commands;
  c.done = step.done;
  c.last_seq = ledger.last_seq();
  const int n_s = static_cast<int>(ledger.last_seq().size());
  for (int id = 0; id < n_s; ++id) c.alive.push_back(actor.sensor_alive(id));
  return c;
}

std::uint64_t CheckpointDigest(const ActorCheckpoint& c) {
  Fnv f;
  for (int v : {c.tick, c.l, c.position, c.n_plans, c.measurements_applied, c.dropped_reports})
    f.Value(v);
  for (bool b : {c.plan_final, c.plan_fail, c.done}) f.Value(b);
  f.Bytes(c.theta.data(), sizeof(double) * static_cast<std::size_t>(c.theta.size()));
  f.Bytes(c.covariance.data(), sizeof(double) * static_cast<std::size_t>(c.covariance.size()));
  for (const SensorCommand& m : c.commands)
    for (int v : {m.sensor_id, m.target_vertex, m.assigned_basis, m.arrive_tick, m.issued_tick})
      f.Value(v);
  for (int s : c.last_seq) f.Value(s);
  for (bool a : c.alive) f.Value(a);
  return f.value();
}

std::string CompareCheckpoints(const ActorCheckpoint& want, const ActorCheckpoint& got) {
  auto ints = [&](const char* what, long a, long b) {
    return a == b ? std::string()
                  : std::string(what) + " " + std::to_string(b) + ", checkpoint " + std::to_string(a);
  };
  for (const std::string& d :
       {ints("tick", want.tick, got.tick), ints("iteration l", want.l, got.l),
        ints("plan_final", want.plan_final, got.plan_final),
        ints("plan_fail", want.plan_fail, got.plan_fail),
        ints("position", want.position, got.position), ints("plans", want.n_plans, got.n_plans),
        ints("measurements applied", want.measurements_applied, got.measurements_applied),
        ints("dropped reports", want.dropped_reports, got.dropped_reports),
        ints("done", want.done, got.done),
        ints("commands", static_cast<long>(want.commands.size()),
             static_cast<long>(got.commands.size()))})
    if (!d.empty()) return d;
  auto same = [](const auto& a, const auto& b) {
    return a.size() == b.size() &&
           std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
  };
  if (!same(want.theta, got.theta)) return "the estimate differs";
  if (want.covariance.rows() != got.covariance.rows() || !same(want.covariance, got.covariance))
    return "the covariance differs";
  for (std::size_t i = 0; i < want.commands.size(); ++i) {
    const SensorCommand &a = want.commands[i], &b = got.commands[i];
    if (a.sensor_id != b.sensor_id || a.target_vertex != b.target_vertex ||
        a.assigned_basis != b.assigned_basis || a.arrive_tick != b.arrive_tick ||
        a.issued_tick != b.issued_tick)
      return "command " + std::to_string(i) + " differs";
  }
  if (want.last_seq != got.last_seq) return "the sensors' last report numbers differ";
  if (want.alive != got.alive) return "the membership differs";
  return "";
}

json CheckpointToJson(const ActorCheckpoint& c) {
  json cmds = json::array();
  for (const SensorCommand& m : c.commands) cmds.push_back(CommandToJson(m));
  json cov = json::array();
  for (Eigen::Index i = 0; i < c.covariance.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < c.covariance.cols(); ++j) row.push_back(c.covariance(i, j));
    cov.push_back(std::move(row));
  }
  std::vector<double> theta(c.theta.data(), c.theta.data() + c.theta.size());
  std::vector<int> alive(c.alive.begin(), c.alive.end());
  return json{{"tick", c.tick},
              {"l", c.l},
              {"plan_final", c.plan_final},
              {"plan_fail", c.plan_fail},
              {"done", c.done},
              {"position", c.position},
              {"plans", c.n_plans},
              {"measurements_applied", c.measurements_applied},
              {"dropped_reports", c.dropped_reports},
              {"pending_commands", cmds},
              {"last_report_seq", c.last_seq},
              {"alive", alive},
              {"theta_hat", theta},
              {"covariance", cov},
              {"digest", Hex(CheckpointDigest(c))}};
}

ActorCheckpoint CheckpointFromJson(const json& j) {
  try {
    ActorCheckpoint c;
    c.tick = j.at("tick").get<int>();
    c.l = j.at("l").get<int>();
    c.plan_final = j.at("plan_final").get<bool>();
    c.plan_fail = j.at("plan_fail").get<bool>();
    c.done = j.at("done").get<bool>();
    c.position = j.at("position").get<int>();
    c.n_plans = j.at("plans").get<int>();
    c.measurements_applied = j.at("measurements_applied").get<int>();
    c.dropped_reports = j.at("dropped_reports").get<int>();
    for (const json& m : j.at("pending_commands")) c.commands.push_back(CommandFromJson(m));
    c.last_seq = j.at("last_report_seq").get<std::vector<int>>();
    for (int a : j.at("alive").get<std::vector<int>>()) c.alive.push_back(a != 0);
    const std::vector<double> theta = j.at("theta_hat").get<std::vector<double>>();
    c.theta = Eigen::Map<const Eigen::VectorXd>(theta.data(), static_cast<Eigen::Index>(theta.size()));
    const json& cov = j.at("covariance");
    const auto n = static_cast<Eigen::Index>(cov.size());
    c.covariance.resize(n, n);
    for (Eigen::Index r = 0; r < n; ++r) {
      const std::vector<double> row = cov.at(static_cast<std::size_t>(r)).get<std::vector<double>>();
      if (static_cast<Eigen::Index>(row.size()) != n)
        throw std::runtime_error("covariance row " + std::to_string(r) + " has " +
                                 std::to_string(row.size()) + " entries, not " + std::to_string(n));
      for (Eigen::Index k = 0; k < n; ++k) c.covariance(r, k) = row[static_cast<std::size_t>(k)];
    }
    if (FromHex(j.at("digest").get<std::string>()) != CheckpointDigest(c))
      throw std::runtime_error("its digest does not match its contents");
    return c;
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("malformed checkpoint: ") + e.what());
  }
}

std::string ReplayJournal(const std::vector<JournalTick>& ticks, ActorNode* actor,
                          ReportLedger* ledger,
                          const std::function<void(const JournalTick&, const ActorStep&)>& after_tick,
                          ActorStep* last_step) {
  int expect = 0;
  for (const JournalTick& t : ticks) {
    if (t.tick != expect)
      return "the journal jumps from tick " + std::to_string(expect - 1) + " to " +
             std::to_string(t.tick);
    ++expect;
    for (const MembershipChange& m : t.changes) {
      if (m.sensor_id < 0 || m.sensor_id >= static_cast<int>(ledger->last_seq().size()))
        return "tick " + std::to_string(t.tick) + ": a membership change of sensor " +
               std::to_string(m.sensor_id);
      if (m.alive) {
        actor->SensorBack(m.sensor_id, t.tick, m.reason);
      } else {
        actor->SensorLost(m.sensor_id, t.tick, m.reason);
      }
    }
    for (const SensorReport& r : t.reports) {
      if (const Reject why = ledger->Check(r); why != Reject::kOk)
        return "tick " + std::to_string(t.tick) + ": report " + std::to_string(r.seq) +
               " of sensor " + std::to_string(r.sensor_id) + " is " + RejectName(why);
      ledger->Take(r);
    }
    ActorStep step = actor->Tick(t.tick, t.reports);
    const std::uint64_t d = CheckpointDigest(SnapshotActor(*actor, t.tick, step, *ledger));
    if (d != t.digest)
      return "tick " + std::to_string(t.tick) + " does not replay to the state it journaled "
             "(digest " + Hex(d) + ", journal " + Hex(t.digest) + ")";
    if (after_tick) after_tick(t, step);
    if (last_step) *last_step = std::move(step);
  }
  return "";
}

// ---- files ----------------------------------------------------------------------------------

ActorJournalFile ActorJournalFile::Create(const std::string& dir, const JournalHeader& header) {
  std::filesystem::create_directories(dir);
  // The header in place (and durable) before the file has any tick.
  util::WriteFileAtomically(JournalPath(dir), HeaderToJson(header).dump() + "\n",
                            util::Sync::kDurable);
  std::filesystem::remove(StatePath(dir));
  util::SyncDirectory(dir);
  return ActorJournalFile(dir);
}

JournalContents ActorJournalFile::Read(const std::string& dir, const JournalHeader& expect,
                                       ActorCheckpoint* state) {
  const std::string path = JournalPath(dir);
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("no actor journal at " + path);
  const std::string all((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  JournalContents out;
  std::vector<std::string> lines;
  std::istringstream in(all);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  // A line without its newline is the one the actor was writing when it died.
  if (!all.empty() && all.back() != '\n') {
    lines.pop_back();
    out.torn_tail = true;
  }
  if (lines.empty()) throw std::runtime_error(path + " has no header line");
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string where = path + ":" + std::to_string(i + 1);
    json j;
    try {
      j = json::parse(lines[i]);
      const std::string type = j.at("type").get<std::string>();
      if (i == 0) {
        if (type != "header") throw std::runtime_error("the first line is not the header");
        out.header = HeaderFromJson(j);
        const JournalHeader& h = out.header;
        if (h.scenario != expect.scenario || h.seed != expect.seed || h.n_s != expect.n_s ||
            h.n_p != expect.n_p || h.final_tick != expect.final_tick)
          throw std::runtime_error("the journal is of another mission (" + h.scenario + ", seed " +
                                   std::to_string(h.seed) + "), not " + expect.scenario +
                                   ", seed " + std::to_string(expect.seed));
      } else if (type == "tick") {
        JournalTick t;
        t.tick = j.at("tick").get<int>();
        for (const json& m : j.at("changes"))
          t.changes.push_back({m.at(0).get<int>(), m.at(1).get<bool>(), m.at(2).get<std::string>()});
        for (const json& r : j.at("reports")) t.reports.push_back(ReportFromJson(r));
        t.digest = FromHex(j.at("digest").get<std::string>());
        out.ticks.push_back(std::move(t));
      } else if (type == "fault") {
        out.faults.push_back({j.at("tick").get<int>(), j.at("kind").get<std::string>()});
      } else {
        throw std::runtime_error("unknown line type '" + type + "'");
      }
    } catch (const std::exception& e) {
      throw std::runtime_error(where + ": " + e.what());
    }
  }
  if (state && !out.ticks.empty()) {
    std::ifstream s(StatePath(dir));
    if (!s && out.ticks.size() == 1) {
      // Died between journaling tick 0 and writing its state: there is no state yet.
      *state = ActorCheckpoint{};
      return out;
    }
    if (!s) throw std::runtime_error("no actor state at " + StatePath(dir));
    try {
      *state = CheckpointFromJson(json::parse(s));
    } catch (const std::exception& e) {
      throw std::runtime_error(StatePath(dir) + ": " + e.what());
    }
  }
  return out;
}

ActorJournalFile ActorJournalFile::Open(const std::string& dir) {
  const std::string path = JournalPath(dir);
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("no actor journal at " + path);
  std::string all((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const std::size_t keep = all.empty() || all.back() == '\n' ? all.size() : all.rfind('\n') + 1;
  if (keep != all.size())
    util::TruncateFile(path, static_cast<long long>(keep), util::Sync::kDurable);
  return ActorJournalFile(dir);
}

ActorJournalFile::ActorJournalFile(std::string dir)
    : dir_(std::move(dir)),
      file_(std::make_shared<util::AppendFile>(JournalPath(dir_), util::Sync::kDurable)) {}

void ActorJournalFile::AppendLine(const std::string& line) {
  // The whole line in one write, then on the disk: the file holds every line completed so far.
  file_->Append(line + "\n");
}

void ActorJournalFile::AppendTick(const JournalTick& t) {
  json changes = json::array(), reports = json::array();
  for (const MembershipChange& m : t.changes) changes.push_back(json::array({m.sensor_id, m.alive, m.reason}));
  for (const SensorReport& r : t.reports) reports.push_back(ReportToJson(r));
  AppendLine(json{{"type", "tick"}, {"tick", t.tick}, {"changes", changes}, {"reports", reports},
                  {"digest", Hex(t.digest)}}
                 .dump());
}

void ActorJournalFile::AppendFault(const JournalFault& f) {
  AppendLine(json{{"type", "fault"}, {"tick", f.tick}, {"kind", f.kind}}.dump());
}

void ActorJournalFile::WriteState(const ActorCheckpoint& c) {
  util::WriteFileAtomically(StatePath(dir_), CheckpointToJson(c).dump() + "\n", util::Sync::kDurable);
}

}  // namespace ipas
