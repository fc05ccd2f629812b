// A sensor agent's checkpoint (faults.sensor_restarts): what its schedule carries from one tick to
// the next, written at the start of every tick before anything of the tick leaves, so that a
// sensor process restarted after a kill continues where its predecessor was: the same vertex,
// the same report numbers and the same noise stream, hence the same reports. One small JSON
// object, rewritten whole each tick (a file in a process, memory in process). Pure: core only.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ipas/sensor_node.h"

namespace ipas::mission {

struct SensorCheckpoint {
  int sensor_id = 0;
  int tick = 0;         // the tick about to begin (its faults struck at most once)
  int incarnation = 0;  // of the process that wrote it
  SensorNodeState node;
  bool commanded = false, dropped = false, was_dropped = false;  // as of tick-1's tick-done
  int reports = 0, measurements = 0, presence_reports = 0;       // counted so far
  nlohmann::json dropped_samples = nlohmann::json::object();     // {"reason": count} so far
  // A network mode (icf | kcf): not the filter, whose prior comes from state transfer, but where
  // every node is (NetworkView, as of tick-1's tick-done), whose estimates the filter's prior is
  // to be made of (TransferSources over step tick-1's topology) and the filter's counts.
  bool networked = false;
  std::vector<int> view;
  std::vector<int> transfer_from;
  long messages_sent = 0, bytes_sent = 0;
};

nlohmann::json ToJson(const SensorCheckpoint& c);
// Throws std::runtime_error naming what is wrong (a missing key, a wrong type, a tick outside
// [0, final_tick], another sensor's checkpoint).
SensorCheckpoint SensorCheckpointFromJson(const nlohmann::json& j, int sensor_id, int final_tick);

// The sensor's checkpoint store: the file runs/<id>/checkpoint/sensor_<k>.json in a process,
// memory in process.
class SensorCheckpointPort {
 public:
  virtual ~SensorCheckpointPort() = default;
  virtual void Save(const SensorCheckpoint& c) = 0;
};

}  // namespace ipas::mission
