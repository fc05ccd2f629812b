// A mission's identity on a DDS domain (docs/PROTOCOL.md, Mission identity): the id names the DDS
// partition of every publisher and subscriber of the mission's participants, so the endpoints of
// two missions on one domain never match, and each participant announces it in its user data.
// No Fast DDS here: the launcher and the command lines check ids with it too.
#pragma once

#include <string>

namespace ipas::transport {

// The mission of processes started without --mission (by hand, `ipas launch`): every process of
// such a mission must be given the same id, and two of them must not share a domain.
inline constexpr const char* kDefaultMission = "default";
// Not an id: a participant in every mission's partition (read-only tools such as `ipas monitor`).
inline constexpr const char* kAnyMission = "*";

// 1 to 64 letters, digits, '_' or '-' (no DDS partition wildcard can hide in one).
inline bool ValidMissionId(const std::string& id) {
  if (id.empty() || id.size() > 64) return false;
  for (char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

// Empty for a valid id, else what is wrong with it (for command lines and exceptions).
inline std::string MissionIdError(const std::string& id) {
  return ValidMissionId(id) ? std::string()
                            : "a mission id is 1 to 64 letters, digits, '_' or '-', got '" + id +
                                  "'";
}

// "ipas_<id>"; "ipas_*" (a partition expression matching every mission) for kAnyMission.
inline std::string MissionPartition(const std::string& mission) { return "ipas_" + mission; }

// The participant's user data announcing its mission: this prefix, then the id.
inline constexpr const char* kMissionUserDataPrefix = "ipas.mission=";

}  // namespace ipas::transport
