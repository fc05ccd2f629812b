// The launcher's live progress line: a read-only participant that follows the actor's
// MissionStatus samples (published at most every 100 ms) and redraws one line on stderr with the
// tick, the simulated time, the plans so far and the state. It never writes, so it cannot change
// the mission.
#pragma once

#include <atomic>
#include <string>
#include <thread>

namespace ipas::cli {

class MissionWatch {
 public:
  // mission: the mission's id (its partition; empty: the default); final_tick: the last tick the
  // mission may reach (the bar's 100%); dt_s: simulated seconds per tick (0 for static IPAS:
  // iterations). Does nothing when !enabled.
  MissionWatch(int domain, const std::string& mission, const std::string& discovery_server,
               int final_tick, double dt_s, bool enabled);
  ~MissionWatch();
  MissionWatch(const MissionWatch&) = delete;
  MissionWatch& operator=(const MissionWatch&) = delete;

 private:
  void Run(int domain, std::string mission, std::string discovery_server, int final_tick,
           double dt_s);
  std::atomic<bool> stop_{false};
  std::atomic<bool> drew_{false};
  std::thread thread_;
};

}  // namespace ipas::cli
