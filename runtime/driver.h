// Runs one role's schedule (mission/actor_role.h, sensor_role.h, field_role.h) in a process:
// advances the role until it waits, then waits on its DDS input in slices of 50 ms, bounded by
// the wait's own bound, ending it early when the peer it names is gone (liveliness) or on
// SIGINT/SIGTERM. The role decides what an ended wait means. Returns the process's exit code:
// 0 done, 3 the role failed (its reason is logged).
#pragma once

#include <chrono>
#include <map>
#include <string>
#include <thread>

#include <spdlog/spdlog.h>

#include "mission/ports.h"
#include "runtime/peer_watch.h"
#include "transport/shutdown.h"

namespace ipas::runtime {

// What the driver needs of a process's DDS ports.
class WaitPort {
 public:
  virtual ~WaitPort() = default;
  // Blocks up to `slice` for a sample of `input` (kept for the role's next take); whether one is
  // there.
  virtual bool Await(mission::Input input, std::chrono::milliseconds slice) = 0;
  // Samples of `input` queued now.
  virtual std::size_t Queued(mission::Input input) = 0;
  // The peer's live writers now.
  virtual int AliveWriters(mission::Peer peer) = 0;
  // Realtime: the wall time of tick k.
  virtual std::chrono::steady_clock::time_point TickTime(int) { return std::chrono::steady_clock::now(); }
};

inline int FailWith(const std::string& why) {
  spdlog::error("{}", why);
  return 3;
}

template <class Role>
int Drive(Role& role, WaitPort& port) {
  using Clock = std::chrono::steady_clock;
  std::map<mission::Peer, PeerWatch> watch;
  mission::Wait cur;
  bool have = false;
  Clock::time_point deadline;
  for (;;) {
    const mission::Progress p = role.Advance();
    if (p.finished) return role.failure().empty() ? 0 : FailWith(role.failure());
    if (p.wait.input == mission::Input::kNone) continue;  // a yield: go on at once
    if (!have || p.wait.input != cur.input || p.wait.key != cur.key) {
      cur = p.wait;
      have = true;
      deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(cur.bound_s));
    }
    auto end = [&](mission::WaitEnd why, mission::Peer who) {
      role.WaitEnded(why, who);
      have = false;
    };
    if (transport::ShutdownRequested()) {
      end(mission::WaitEnd::kShutdown, mission::Peer::kNone);
      continue;
    }
    if (cur.input == mission::Input::kWallTime) {
      const Clock::time_point at = port.TickTime(cur.tick);
      while (Clock::now() < at && !transport::ShutdownRequested())
        std::this_thread::sleep_for(std::min<Clock::duration>(at - Clock::now(),
                                                              std::chrono::milliseconds(50)));
      have = false;
      continue;
    }
    if (Clock::now() >= deadline) {
      end(mission::WaitEnd::kExpired, mission::Peer::kNone);
      continue;
    }
    const bool got = port.Await(cur.input, std::chrono::milliseconds(50));
    // The peers are watched on every pass, also when a sample came: a watch consulted only when
    // none came would never see a peer that always sent in time alive, and so never call it
    // gone. A gone peer ends the wait once nothing came (always, for a wait that says so).
    for (mission::Peer peer : {cur.peer, cur.peer2}) {
      if (peer == mission::Peer::kNone) continue;
      const bool gone = watch[peer].Gone(port.AliveWriters(peer), cur.grace_s);
      if (gone && (!got || cur.peer_any_pass) &&
          (!cur.peer_needs_empty || port.Queued(cur.input) == 0)) {
        end(mission::WaitEnd::kPeerGone, peer);
        break;
      }
    }
  }
}

}  // namespace ipas::runtime
