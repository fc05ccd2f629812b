// What every mission process shares: the DDS participant from the process options, the log
// port (spdlog), the bounds on leaving.
#pragma once

#include <chrono>
#include <string>

#include <spdlog/spdlog.h>

#include "config/scenario.h"
#include "mission/ports.h"
#include "mission/setup.h"
#include "runtime/process_options.h"
#include "transport/participant.h"

namespace ipas::runtime {

transport::ParticipantOptions Participant(const ProcessOptions& o);

// How long a peer waits for a lapsed actor: longer when the actor is supervised
// (faults.actor_restarts), as its successor must start and replay its journal.
double ActorGrace(const config::Scenario& sc);

// Leaving, a writer waits this long at most for acknowledgments: a peer that died is only
// unmatched after the participant lease (6 s, configs/qos/ipas_profiles.xml).
inline constexpr double kAckBound = 6.0;

inline std::chrono::duration<double> Seconds(double s) { return std::chrono::duration<double>(s); }

// The role's log lines, through spdlog.
template <class Base>
class Logged : public Base {
 public:
  void Info(const std::string& line) override { spdlog::info("{}", line); }
  void Warn(const std::string& line) override { spdlog::warn("{}", line); }
};

}  // namespace ipas::runtime
