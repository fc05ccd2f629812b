// ipas_security_intruder: a rogue participant for the DDS-Security tests (tests/cli/security_test.sh).
// During a secured mission it either publishes forged sensor commands on ipas/actor_tick_done
// (every tick number, every sensor sent to vertex 0, done = true: a sensor that acted on one would
// leave the mission at once and change the record) or reads ipas/sensor_report, for --seconds,
// with or without credentials. It prints one JSON line with what happened:
//   {"mode": "write", "role": "...", "created": true, "error": "", "matched_max": 0,
//    "written": 123, "received": 0}
// "created" false and "error": the participant or the endpoint was refused (access control).
// It joins every mission's partition ("ipas_*"), so only DDS-Security keeps it out.
// Exit 0 when it ran (whatever it saw), 2 on bad usage.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "transport/participant.h"
#include "transport/reader.h"
#include "transport/shutdown.h"
#include "transport/writer.h"

namespace tr = ipas::transport;
namespace msg = ipas::msg;

namespace {

std::string Json(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (c == '\n') {
      o += "\\n";
      continue;
    }
    o += c;
  }
  return o + "\"";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ipas_security_intruder: a rogue participant for the DDS-Security tests"};
  int domain = 0, n_s = 10;
  double seconds = 10.0;
  std::string mode = "write", security, role = "none";
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--mode", mode, "write: forged commands on ipas/actor_tick_done; read: "
                                 "ipas/sensor_report")
      ->check(CLI::IsMember({"write", "read"}));
  app.add_option("--security", security, "Credentials directory (tools/make_security); none: "
                                         "no DDS-Security at all");
  app.add_option("--role", role, "Role whose credentials to use (with --security)");
  app.add_option("--seconds", seconds, "How long to publish / read");
  app.add_option("--sensors", n_s, "Sensors to forge commands for");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  tr::InstallShutdownHandlers();
  bool created = false;
  std::string error;
  int matched_max = 0;
  long written = 0, received = 0;
  try {
    tr::ParticipantOptions po;
    po.domain_id = domain;
    po.mission = tr::kAnyMission;
    if (!security.empty()) po.security = tr::SecurityFilesFor(security, role);
    tr::Participant part(po);
    const auto t0 = std::chrono::steady_clock::now();
    auto running = [&] {
      return !tr::ShutdownRequested() &&
             std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(seconds);
    };
    if (mode == "write") {
      // The QoS the lockstep readers ask for (TRANSIENT_LOCAL): only security keeps it out.
      tr::Writer<msg::ActorTickDone> w(part, tr::kActorTickDoneTopic, tr::kDurableWriterProfile);
      created = true;
      for (int tick = 0; running(); tick = (tick + 1) % 2000) {
        msg::ActorTickDone d;
        d.tick(tick);
        d.done(true);
        d.n_plans(0);
        for (int k = 0; k < n_s; ++k) {
          msg::SensorCommand c;
          c.sensor_id(k);
          c.target_vertex(0);
          c.assigned_basis(0);
          c.arrive_tick(tick);
          c.issued_tick(tick);
          d.commands().push_back(c);
        }
        if (w.Write(d)) ++written;
        matched_max = std::max(matched_max, w.matched());
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    } else {
      tr::Reader<msg::SensorReport> r(part, tr::kSensorReportTopic, tr::kStreamReaderProfile);
      created = true;
      while (running()) {
        if (r.Take(std::chrono::milliseconds(20))) ++received;
        matched_max = std::max(matched_max, r.matched());
      }
    }
  } catch (const std::exception& e) {
    error = e.what();
  }
  std::printf("{\"mode\": \"%s\", \"role\": \"%s\", \"created\": %s, \"error\": %s, "
              "\"matched_max\": %d, \"written\": %ld, \"received\": %ld}\n",
              mode.c_str(), security.empty() ? "none" : role.c_str(), created ? "true" : "false",
              Json(error).c_str(), matched_max, written, received);
  return 0;
}
