// Scripted ports for the roles' schedules (mission/*_role.h): the test puts samples in, reads
// what the role sent, and plays the other roles itself.
#pragma once

#include <deque>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "config/mission_setup.h"
#include "config/scenario.h"
#include "mission/memory_ports.h"
#include "mission/ports.h"
#include "mission/setup.h"

namespace ipas::test_support {

template <class T>
std::optional<T> Pop(std::deque<T>& q) {
  if (q.empty()) return std::nullopt;
  T x = q.front();
  q.pop_front();
  return x;
}

struct Logs {
  std::vector<std::string> info, warn;
  bool Warned(const std::string& s) const {
    for (const std::string& w : warn)
      if (w.find(s) != std::string::npos) return true;
    return false;
  }
};

class ScriptedActor final : public mission::ActorPorts {
 public:
  std::deque<mission::FromWriter<SensorReport>> reports;
  std::set<long> lapsed;
  std::vector<mission::TickDone> done;
  std::vector<PlanRecord> plans;
  std::vector<SensorFault> strikes;
  std::vector<mission::StatusUpdate> status;
  Logs log;
  mission::memory::Journal journal;
  bool journaled = false;
  mission::JournalPort* files = nullptr;  // a journal on files instead (mission/file_journal.h)

  void Info(const std::string& l) override { log.info.push_back(l); }
  void Warn(const std::string& l) override { log.warn.push_back(l); }
  void Strike(const SensorFault& f) override { strikes.push_back(f); }
  std::optional<mission::FromWriter<SensorReport>> TakeReport() override { return Pop(reports); }
  std::optional<mission::ClockTick> TakeClock() override { return std::nullopt; }
  bool WriterLapsed(long w) override { return lapsed.count(w) > 0; }
  bool PublishPlan(const PlanRecord& p) override {
    plans.push_back(p);
    return true;
  }
  bool PublishTickDone(const mission::TickDone& d) override {
    done.push_back(d);
    return true;
  }
  void PublishStatus(const mission::StatusUpdate& s) override { status.push_back(s); }
  mission::ConsensusPort* Consensus() override { return nullptr; }
  mission::JournalPort* Journal() override {
    return files != nullptr ? files : (journaled ? &journal : nullptr);
  }
  bool Rejoin(int, bool) override { return true; }
};

class ScriptedSensor final : public mission::SensorPorts {
 public:
  std::deque<mission::TickDone> done;
  std::deque<mission::TruthSample> truth;
  std::deque<mission::ClockTick> clock;
  std::vector<SensorReport> reports;
  std::vector<SensorFault> strikes;
  Logs log;
  void Info(const std::string& l) override { log.info.push_back(l); }
  void Warn(const std::string& l) override { log.warn.push_back(l); }
  void Strike(const SensorFault& f) override { strikes.push_back(f); }
  std::optional<mission::TickDone> TakeTickDone() override { return Pop(done); }
  std::optional<mission::TruthSample> TakeTruth() override { return Pop(truth); }
  std::optional<mission::ClockTick> TakeClock() override { return Pop(clock); }
  bool PublishReport(const SensorReport& r) override {
    reports.push_back(r);
    return true;
  }
  mission::ConsensusPort* Consensus() override { return nullptr; }
};

class ScriptedField final : public mission::FieldPorts {
 public:
  std::deque<mission::TickDone> done;
  std::deque<PlanRecord> plans;
  std::vector<mission::TruthSample> truth;
  std::vector<mission::ClockTick> clock;
  Logs log;
  void Info(const std::string& l) override { log.info.push_back(l); }
  void Warn(const std::string& l) override { log.warn.push_back(l); }
  std::optional<mission::TickDone> TakeTickDone() override { return Pop(done); }
  std::optional<PlanRecord> TakePlan() override { return Pop(plans); }
  bool PublishTruth(const mission::TruthSample& t) override {
    truth.push_back(t);
    return true;
  }
  bool PublishClock(const mission::ClockTick& c) override {
    clock.push_back(c);
    return true;
  }
  bool ActorGone() override { return false; }
};

// A scenario of configs/ as a mission setup (it owns its problem).
inline mission::MissionSetup MissionOf(const std::string& file) {
  return config::MakeMission(
      config::LoadScenario(std::string(IPAS_SOURCE_DIR) + "/configs/" + file));
}

}  // namespace ipas::test_support
