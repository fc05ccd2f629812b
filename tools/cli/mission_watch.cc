#include "mission_watch.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <exception>

#include "transport/participant.h"
#include "transport/reader.h"

namespace ipas::cli {

namespace tr = ipas::transport;

MissionWatch::MissionWatch(int domain, const std::string& mission,
                           const std::string& discovery_server, int final_tick, double dt_s,
                           bool enabled) {
  if (!enabled) return;
  thread_ = std::thread(&MissionWatch::Run, this, domain, mission, discovery_server, final_tick,
                        dt_s);
}

MissionWatch::~MissionWatch() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  if (drew_) std::fprintf(stderr, "\n");
}

void MissionWatch::Run(int domain, std::string mission, std::string discovery_server,
                       int final_tick, double dt_s) {
  try {
    tr::ParticipantOptions po;
    po.domain_id = domain;
    if (!mission.empty()) po.mission = mission;
    if (!discovery_server.empty() && !tr::ParseDiscoveryServer(discovery_server, &po)) return;
    tr::Participant part(po);
    tr::Reader<msg::MissionStatus> status_r(part, tr::kMissionStatusTopic, tr::kStateReaderProfile);
    const bool tty = isatty(STDERR_FILENO) != 0;
    const auto t0 = std::chrono::steady_clock::now();
    auto last_line = t0;
    while (!stop_) {
      std::optional<msg::MissionStatus> s = status_r.Take(std::chrono::milliseconds(50));
      if (!s) continue;
      // Off a terminal (logs, CI) one line every 2 s is enough.
      const auto now = std::chrono::steady_clock::now();
      if (!tty && s->state() == msg::MISSION_RUNNING && now - last_line < std::chrono::seconds(2))
        continue;
      last_line = now;
      const double frac = final_tick > 0 ? static_cast<double>(s->tick()) / final_tick : 1.0;
      const int width = 24, fill = static_cast<int>(frac * width + 0.5);
      const double wall = std::chrono::duration<double>(now - t0).count();
      char when[48];
      if (dt_s > 0.0) {
        std::snprintf(when, sizeof when, "t=%6.2f s", s->tick() * dt_s);
      } else {
        std::snprintf(when, sizeof when, "iteration %d", s->tick() + 1);
      }
      std::fprintf(stderr, "%s[%.*s%*s] tick %d/%d  %s  plans %d  l=%d  %.1f s wall%s%s",
                   tty ? "\r" : "", fill, "########################", width - fill, "",
                   s->tick(), final_tick, when, s->plans(), s->l(), wall,
                   s->state() == msg::MISSION_RUNNING ? "" : "  ",
                   s->state() == msg::MISSION_RUNNING ? "" : s->reason().c_str());
      if (!tty) std::fprintf(stderr, "\n");
      std::fflush(stderr);
      drew_ = tty;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ipas: no live progress (%s)\n", e.what());
  }
}

}  // namespace ipas::cli
