// The actor's DDS ports: the report and clock readers, the tick-done, plan and status writers,
// the consensus link (network modes) and the checkpoint files.
#pragma once

#include <array>
#include <chrono>
#include <map>
#include <memory>
#include <optional>

#include "ipas/actor_journal.h"
#include "mission/ports.h"
#include "runtime/consensus_link.h"
#include "runtime/driver.h"
#include "runtime/process.h"
#include "transport/reader.h"
#include "transport/writer.h"

namespace ipas::actor {

// The checkpoint files (ipas/actor_journal.h) as the role's journal port. The journal is read
// once, before the participant (it says which restart this is); Read() gives that reading.
class JournalFiles final : public mission::JournalPort {
 public:
  explicit JournalFiles(std::string dir) : dir_(std::move(dir)) {}
  // Reads the journal and state (throws std::runtime_error on a bad journal).
  void Load(const JournalHeader& h);
  const JournalContents& contents() const { return contents_; }
  void Create(const JournalHeader& h) override;
  JournalContents Read(const JournalHeader& h, ActorCheckpoint* state) override;
  void Reopen() override;
  void AppendTick(const JournalTick& t) override { file_->AppendTick(t); }
  void AppendFault(const JournalFault& f) override { file_->AppendFault(f); }
  void WriteState(const ActorCheckpoint& c) override { file_->WriteState(c); }

 private:
  std::string dir_;
  bool loaded_ = false;
  JournalContents contents_;
  ActorCheckpoint state_;
  std::unique_ptr<ActorJournalFile> file_;
};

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
  std::unique_ptr<JournalFiles> journal;

 private:
  double wait_s_;
  std::optional<transport::FromWriter<msg::SensorReport>> held_report_;
  std::optional<msg::ClockTick> held_clock_;
  std::map<transport::WriterId, long> writer_ids_;  // report writers by the order seen
  std::map<long, transport::WriterId> writers_;
  std::chrono::steady_clock::time_point last_status_;
};

}  // namespace ipas::actor
