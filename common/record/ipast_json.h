// Lossless JSON for the two halves of a mission (IPAST and static IPAS) that separate processes
// produce: the actor's outcome (plans, reconfigurations, timeline, counters) and the referee's
// scores. The distributed launcher merges them into the same result the in-process engine
// returns. Doubles round-trip bit for bit (17 significant digits); NaN travels as null.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "ipas/ipast.h"
#include "ipas/mission.h"

namespace ipas::record {

// The JSON document in `path` (a process's output: actor.json, referee.json). Throws
// std::runtime_error naming the file: missing or unreadable (with the system's reason), or not
// one whole JSON document (with the parser's reason).
nlohmann::json ReadJsonFile(const std::string& path);

nlohmann::json ActorOutcomeToJson(const IpastMissionResult& r);
void ActorOutcomeFromJson(const nlohmann::json& j, IpastMissionResult* r);

nlohmann::json RefereeToJson(const IpastMissionResult& r);
void RefereeFromJson(const nlohmann::json& j, IpastMissionResult* r);

// Static IPAS: the actor's iterations and the referee's per-iteration scores.
nlohmann::json StaticActorOutcomeToJson(const IpasResult& r, int dropped_reports);
void StaticActorOutcomeFromJson(const nlohmann::json& j, IpasResult* r, int* dropped_reports);
nlohmann::json StaticRefereeToJson(const StaticMissionResult& r);
void StaticRefereeFromJson(const nlohmann::json& j, StaticMissionResult* r);

}  // namespace ipas::record
