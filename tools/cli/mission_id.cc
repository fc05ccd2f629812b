#include "mission_id.h"

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <random>

namespace ipas::cli {

namespace {

// SplitMix64's finaliser: every input bit reaches every output bit.
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

std::string NewMissionId() {
  std::random_device rd;
  const std::uint64_t random = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  const auto now = static_cast<std::uint64_t>(
      std::chrono::system_clock::now().time_since_epoch().count());
  const std::uint64_t id =
      Mix(random ^ Mix(now ^ (static_cast<std::uint64_t>(getpid()) << 40)));
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(id));
  return text;
}

bool OutputsOfMission(const std::string& mission, const nlohmann::json& actor,
                      const nlohmann::json& referee, const std::string& dir) {
  bool ok = true;
  for (const auto& [json, file] : {std::pair{&actor, "actor.json"}, {&referee, "referee.json"}}) {
    const std::string theirs = json->value("mission_id", std::string());
    if (theirs == mission) continue;
    std::fprintf(stderr, "ipas: %s/%s is the output of mission '%s', not of this mission %s\n",
                 dir.c_str(), file, theirs.c_str(), mission.c_str());
    ok = false;
  }
  return ok;
}

}  // namespace ipas::cli
