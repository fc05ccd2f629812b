// A fresh mission id for `ipas run` (docs/PROTOCOL.md, Mission identity).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace ipas::cli {

// 16 lowercase hex digits (64 bits) from the system's random source mixed with this process's
// id and the time, so two launchers on one host or network practically never pick the same.
std::string NewMissionId();

// Whether the actor's and the field simulator's outputs (dir/actor.json, dir/referee.json) both
// name `mission` as theirs; if not, says which does not on stderr.
bool OutputsOfMission(const std::string& mission, const nlohmann::json& actor,
                      const nlohmann::json& referee, const std::string& dir);

}  // namespace ipas::cli
