// `ipas monitor`: a read-only live view of any mission running on a DDS domain. It only reads
// (tick-done, plans, the clock's stop tick) and never writes, so it cannot disturb the lockstep.
#pragma once

#include <string>

namespace ipas::cli {

// Prints a line per plan and a progress line every `every` ticks until the stop tick, or until
// `idle_s` seconds pass without a sample, of the mission `mission` (transport::kAnyMission: of
// every mission on the domain; a line names each mission seen there). Returns 0 after a stop tick, 1 on idle timeout.
// security_dir not empty: DDS-Security with the monitor role's credentials from that directory
// (tools/make_security), which may only subscribe.
// discovery_server not empty: ADDR:PORT[,ADDR:PORT] of the mission's Discovery Server(s) (what
// `ipas run` prints as "discovery server ... listening on"), whose clients never hear a
// multicast participant.
int RunMonitor(int domain, const std::string& mission, double idle_s, int every,
               const std::string& security_dir = "", const std::string& discovery_server = "");

}  // namespace ipas::cli
