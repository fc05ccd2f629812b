// Whether a peer process is gone: its writers, seen alive, have had no live writer (by their
// 1 s liveliness lease) for a grace period. A dead process is noticed within ~4 s, while a short
// partition or a burst of lost liveliness announcements heals without ending the mission.
#pragma once

#include <chrono>

namespace ipas::runtime {

// The grace for most peers, and for a supervised actor (faults.actor_restarts: its successor
// must start, be discovered and replay its journal, measured ~2 s on a 2-core machine).
inline constexpr double kGoneGrace = 3.0;
inline constexpr double kRestartGrace = 15.0;

class PeerWatch {
 public:
  using Clock = std::chrono::steady_clock;
  // alive: the peer's live writers now. True once the peer is gone.
  bool Gone(int alive, double grace_s) {
    if (alive > 0) {
      seen_ = true;
      lapsed_ = false;
      return false;
    }
    if (!seen_) return false;
    if (!lapsed_) {
      lapsed_ = true;
      since_ = Clock::now();
    }
    return Clock::now() - since_ > std::chrono::duration<double>(grace_s);
  }

 private:
  bool seen_ = false, lapsed_ = false;
  Clock::time_point since_;
};

}  // namespace ipas::runtime
