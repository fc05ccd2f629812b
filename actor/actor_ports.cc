#include "actor/actor_ports.h"

#include <algorithm>

#include "runtime/faults.h"
#include "runtime/wire.h"

namespace ipas::actor {

namespace tr = ipas::transport;
using runtime::Seconds;

Ports::Ports(const tr::Participant& part, bool realtime, const runtime::ProcessOptions& o)
    : report_r(part, tr::kSensorReportTopic,
               realtime ? tr::kStreamReaderProfile : tr::kDurableReaderProfile),
      // Subscribed so the clock master counts the actor among the participants before tick 0
      // (and, in realtime, the actor's tick driver).
      clock_r(part, tr::kClockTickTopic, tr::kStreamReaderProfile),
      done_w(part, tr::kActorTickDoneTopic,
             realtime ? tr::kStreamWriterProfile : tr::kDurableWriterProfile),
      plan_w(part, tr::kPlanTopic, tr::kStreamWriterProfile),
      status_w(part, tr::kMissionStatusTopic, tr::kStateWriterProfile),
      wait_s_(o.wait_s),
      last_status_(std::chrono::steady_clock::now() - std::chrono::seconds(1)) {}

void Ports::Strike(const SensorFault& f) { runtime::StrikeProcess(f.tick, f); }

std::optional<mission::FromWriter<SensorReport>> Ports::TakeReport() {
  std::optional<tr::FromWriter<msg::SensorReport>> r = std::move(held_report_);
  held_report_.reset();
  if (!r) r = report_r.TakeFrom(std::chrono::milliseconds(0));
  if (!r) return std::nullopt;
  auto [it, fresh] = writer_ids_.emplace(r->writer, static_cast<long>(writer_ids_.size()));
  if (fresh) writers_[it->second] = r->writer;
  return mission::FromWriter<SensorReport>{runtime::FromWire(r->sample), it->second};
}

std::optional<mission::ClockTick> Ports::TakeClock() {
  std::optional<msg::ClockTick> c = std::move(held_clock_);
  held_clock_.reset();
  if (!c) c = clock_r.Take(std::chrono::milliseconds(0));
  if (!c) return std::nullopt;
  return runtime::FromWire(*c);
}

bool Ports::WriterLapsed(long writer) {
  const auto it = writers_.find(writer);
  return it != writers_.end() && report_r.WriterLapsed(it->second);
}

bool Ports::PublishPlan(const PlanRecord& p) { return plan_w.Write(runtime::ToWire(p)); }

bool Ports::PublishTickDone(const mission::TickDone& d) { return done_w.Write(runtime::ToWire(d)); }

void Ports::PublishStatus(const mission::StatusUpdate& s) {
  // Live status for monitors and the launcher's progress line: at most every 100 ms, and last.
  const auto now = std::chrono::steady_clock::now();
  if (s.state == mission::MissionState::kRunning && now - last_status_ < std::chrono::milliseconds(100))
    return;
  (void)status_w.Write(runtime::ToWire(s));  // best effort: progress only
  last_status_ = now;
}

bool Ports::Rejoin(int live_sensors, bool mission_over) {
  const bool field_here =
      plan_w.WaitForMatched(1, Seconds(mission_over ? std::min(wait_s_, 3.0) : wait_s_));
  if (field_here && !mission_over)
    report_r.WaitForMatched(live_sensors, Seconds(std::min(wait_s_, 5.0)));
  return field_here;
}

bool Ports::Await(mission::Input in, std::chrono::milliseconds slice) {
  if (in == mission::Input::kConsensus) return link->Await(slice);
  if (in == mission::Input::kClock) {
    if (!held_clock_) held_clock_ = clock_r.Take(slice);
    return held_clock_.has_value();
  }
  // Reports (lockstep) wake on the consensus inbox too: a restarted sensor asks for this node's
  // estimate before it reports (state transfer), so it must be answered while waiting.
  if (link && !held_report_) {
    const std::chrono::milliseconds part = slice / 5;
    for (int i = 0; i < 5 && !held_report_; ++i) {
      held_report_ = report_r.TakeFrom(part);
      if (!held_report_ && link->Await(std::chrono::milliseconds(0))) return true;
    }
    return held_report_.has_value();
  }
  if (!held_report_) held_report_ = report_r.TakeFrom(slice);
  return held_report_.has_value();
}

std::size_t Ports::Queued(mission::Input in) {
  if (in == mission::Input::kConsensus) return link->queued();
  if (in == mission::Input::kClock) return clock_r.queued() + (held_clock_ ? 1 : 0);
  return report_r.queued() + (held_report_ ? 1 : 0);
}

}  // namespace ipas::actor
