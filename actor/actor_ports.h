// The actor's DDS ports: the report and clock readers, the tick-done, plan and status writers,
// the consensus link (network modes) and the checkpoint files.
#pragma once

#include <array>
#include <chrono>
#include <map>
#include <memory>
#include <optional>

#include "mission/file_journal.h"
#include "mission/ports.h"
#include "runtime/consensus_link.h"
#include "runtime/driver.h"
#include "runtime/process.h"
#include "transport/reader.h"
#include "transport/writer.h"

namespace ipas::actor {

class Ports final : public runtime::Logged<mission::ActorPorts>, public runtime::WaitPort {
 public:
  Ports(const transport::Participant& part, bool realtime, const runtime::ProcessOptions& o);

  void Strike(const SensorFault& f) override;
  std::optional<mission::FromWriter<SensorReport>> TakeReport() override;
  std::optional<mission::ClockTick> TakeClock() override;
  bool WriterLapsed(long writer) override;
  bool PublishPlan(const PlanRecord& p) override;
  bool PublishTickDone(const mission::TickDone& d) override;
  void PublishStatus(const mission::StatusUpdate& s) override;
  mission::ConsensusPort* Consensus() override { return link.get(); }
  mission::JournalPort* Journal() override { return journal.get(); }
  bool Rejoin(int live_sensors, bool mission_over) override;

  bool Await(mission::Input in, std::chrono::milliseconds slice) override;
  std::size_t Queued(mission::Input in) override;
  int AliveWriters(mission::Peer) override { return clock_r.alive_writers(); }

  transport::Reader<msg::SensorReport> report_r;
  transport::Reader<msg::ClockTick> clock_r;
  transport::Writer<msg::ActorTickDone> done_w;
  transport::Writer<msg::Plan> plan_w;
  transport::Writer<msg::MissionStatus> status_w;
  std::unique_ptr<runtime::ConsensusLink> link;
  std::unique_ptr<mission::FileJournal> journal;

 private:
  double wait_s_;
  std::optional<transport::FromWriter<msg::SensorReport>> held_report_;
  std::optional<msg::ClockTick> held_clock_;
  std::map<transport::WriterId, long> writer_ids_;  // report writers by the order seen
  std::map<long, transport::WriterId> writers_;
  std::chrono::steady_clock::time_point last_status_;
};

}  // namespace ipas::actor
