// Writer<T>/Reader<T> over Fast DDS within one process: every IDL type arrives field by field as
// sent; a full queue counts its drops; TRANSIENT_LOCAL state reaches a late joiner; a KEEP_ALL
// burst beyond Fast DDS's default 400-sample limit arrives complete and in order; endpoints of
// two missions on one domain never match, and each participant names the other mission once.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <climits>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "transport/participant.h"
#include "transport/reader.h"
#include "transport/types.h"
#include "transport/writer.h"

#ifndef IPAS_TEST_DOMAIN
#error "IPAS_TEST_DOMAIN must be defined by the build"
#endif

namespace {

namespace tr = ipas::transport;
namespace msg = ipas::msg;
using std::chrono::milliseconds;

constexpr auto kMatchTimeout = milliseconds(5000);
constexpr auto kSampleTimeout = milliseconds(5000);

tr::ParticipantOptions TestParticipant() {
  tr::ParticipantOptions o;
  o.domain_id = IPAS_TEST_DOMAIN;
  return o;
}

// CTest runs each TEST as its own process, possibly beside another build's run of the same test
// on this domain: the process id in the topic keeps their samples apart.
std::string TopicFor(const std::string& name) {
  return "ipas_test/" + std::to_string(getpid()) + "/" + name;
}

// Sends `sent` from one participant and returns what a second participant received.
template <class T>
T RoundTrip(const T& sent, const std::string& name, const char* writer_profile,
            const char* reader_profile) {
  tr::Participant a(TestParticipant()), b(TestParticipant());
  tr::Writer<T> writer(a, TopicFor(name), writer_profile);
  tr::Reader<T> reader(b, TopicFor(name), reader_profile);
  EXPECT_TRUE(writer.WaitForMatched(1, kMatchTimeout));
  EXPECT_TRUE(reader.WaitForMatched(1, kMatchTimeout));
  EXPECT_TRUE(writer.Write(sent));
  auto got = reader.Take(kSampleTimeout);
  EXPECT_TRUE(got.has_value()) << "no " << name << " within " << kSampleTimeout.count() << " ms";
  EXPECT_EQ(reader.counters().dropped, 0u);
  return got.value_or(T{});
}

msg::SensorCommand Command(int sensor_id, int target, int basis, int arrive, int issued) {
  msg::SensorCommand c;
  c.sensor_id(sensor_id);
  c.target_vertex(target);
  c.assigned_basis(basis);
  c.arrive_tick(arrive);
  c.issued_tick(issued);
  return c;
}

TEST(TransportEndpoints, ClockTickArrivesFieldByField) {
  msg::ClockTick s;
  s.tick(INT_MAX);
  s.time_s(0.1 * 3);  // not a short binary fraction: must arrive bit for bit
  s.stop(true);
  const msg::ClockTick r = RoundTrip(s, "clock_tick", tr::kStreamWriterProfile,
                                     tr::kStreamReaderProfile);
  EXPECT_EQ(r.tick(), INT_MAX);
  EXPECT_EQ(r.time_s(), 0.1 * 3);
  EXPECT_TRUE(r.stop());
}

TEST(TransportEndpoints, SensorCommandArrivesFieldByField) {
  const msg::SensorCommand r = RoundTrip(Command(7, 1234, -1, 61, 20), "sensor_command",
                                         tr::kStreamWriterProfile, tr::kStreamReaderProfile);
  EXPECT_EQ(r.sensor_id(), 7);
  EXPECT_EQ(r.target_vertex(), 1234);
  EXPECT_EQ(r.assigned_basis(), -1);
  EXPECT_EQ(r.arrive_tick(), 61);
  EXPECT_EQ(r.issued_tick(), 20);
}

TEST(TransportEndpoints, SensorReportArrivesFieldByField) {
  msg::SensorReport s;
  s.sensor_id(3);
  s.tick(INT_MIN);
  s.state(msg::SENSOR_MEASURING);
  s.vertex(99);
  s.assigned_basis(12);
  s.has_measurement(true);
  s.z(-1.0 / 3.0);
  const msg::SensorReport r = RoundTrip(s, "sensor_report", tr::kStreamWriterProfile,
                                        tr::kStreamReaderProfile);
  EXPECT_EQ(r.sensor_id(), 3);
  EXPECT_EQ(r.tick(), INT_MIN);
  EXPECT_EQ(r.state(), msg::SENSOR_MEASURING);
  EXPECT_EQ(r.vertex(), 99);
  EXPECT_EQ(r.assigned_basis(), 12);
  EXPECT_TRUE(r.has_measurement());
  EXPECT_EQ(r.z(), -1.0 / 3.0);
}

TEST(TransportEndpoints, PlanArrivesFieldByField) {
  msg::Plan s;
  s.index(4);
  s.l(3);
  s.tick(180);
  s.ready_tick(200);
  s.vertices({0, 1, 2, 2, 2, 42, 399});  // repeated vertices are waits
  s.estimated_cost(17.25);
  s.variance(0.1 + 0.2);
  s.eps1(1e-300);
  s.accepted(true);
  s.status(msg::PLAN_NO_PATH_IN_WINDOW);
  const msg::Plan r = RoundTrip(s, "plan", tr::kStateWriterProfile, tr::kStateReaderProfile);
  EXPECT_EQ(r.index(), 4);
  EXPECT_EQ(r.l(), 3);
  EXPECT_EQ(r.tick(), 180);
  EXPECT_EQ(r.ready_tick(), 200);
  EXPECT_EQ(r.vertices(), (std::vector<int32_t>{0, 1, 2, 2, 2, 42, 399}));
  EXPECT_EQ(r.estimated_cost(), 17.25);
  EXPECT_EQ(r.variance(), 0.1 + 0.2);
  EXPECT_EQ(r.eps1(), 1e-300);
  EXPECT_TRUE(r.accepted());
  EXPECT_EQ(r.status(), msg::PLAN_NO_PATH_IN_WINDOW);
}

TEST(TransportEndpoints, MissionStatusArrivesFieldByField) {
  msg::MissionStatus s;
  s.tick(800);
  s.state(msg::MISSION_ABORTED);
  s.l(9);
  s.plans(11);
  s.actor_vertex(57);
  s.plan_final(false);
  s.reason("sensor 2 lost (liveliness)");
  const msg::MissionStatus r = RoundTrip(s, "mission_status", tr::kStateWriterProfile,
                                         tr::kStateReaderProfile);
  EXPECT_EQ(r.tick(), 800);
  EXPECT_EQ(r.state(), msg::MISSION_ABORTED);
  EXPECT_EQ(r.l(), 9);
  EXPECT_EQ(r.plans(), 11);
  EXPECT_EQ(r.actor_vertex(), 57);
  EXPECT_FALSE(r.plan_final());
  EXPECT_EQ(r.reason().to_string(), "sensor 2 lost (liveliness)");
}

TEST(TransportEndpoints, ActorTickDoneArrivesWithItsCommandsInOrder) {
  msg::ActorTickDone s;
  s.tick(41);
  s.commands({Command(0, 10, 5, 81, 41), Command(1, 11, -1, 81, 41), Command(4, 12, 2, 90, 41)});
  const msg::ActorTickDone r = RoundTrip(s, "actor_tick_done", tr::kStreamWriterProfile,
                                         tr::kStreamReaderProfile);
  EXPECT_EQ(r.tick(), 41);
  ASSERT_EQ(r.commands().size(), 3u);
  const int ids[] = {0, 1, 4}, targets[] = {10, 11, 12}, bases[] = {5, -1, 2},
            arrives[] = {81, 81, 90};
  for (std::size_t k = 0; k < 3; ++k) {
    SCOPED_TRACE("command " + std::to_string(k));
    EXPECT_EQ(r.commands()[k].sensor_id(), ids[k]);
    EXPECT_EQ(r.commands()[k].target_vertex(), targets[k]);
    EXPECT_EQ(r.commands()[k].assigned_basis(), bases[k]);
    EXPECT_EQ(r.commands()[k].arrive_tick(), arrives[k]);
    EXPECT_EQ(r.commands()[k].issued_tick(), 41);
  }
}

TEST(TransportEndpoints, PingArrivesWithItsWholePayload) {
  msg::Ping s;
  s.session(0xfedcba9876543210ull);
  s.seq(UINT32_MAX);
  std::vector<uint8_t> payload(65536);
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<uint8_t>(i * 7 + 3);
  s.payload(payload);
  const msg::Ping r = RoundTrip(s, "ping", tr::kStreamWriterProfile, tr::kStreamReaderProfile);
  EXPECT_EQ(r.session(), 0xfedcba9876543210ull);
  EXPECT_EQ(r.seq(), UINT32_MAX);
  EXPECT_EQ(r.payload(), payload);
}

TEST(TransportEndpoints, FullQueueKeepsTheOldestAndCountsDrops) {
  constexpr std::size_t kCapacity = 4;
  constexpr int kSent = 10;
  tr::Participant p(TestParticipant());
  tr::Writer<msg::ClockTick> writer(p, TopicFor("full_queue"), tr::kStreamWriterProfile);
  tr::Reader<msg::ClockTick> reader(p, TopicFor("full_queue"), tr::kStreamReaderProfile, kCapacity);
  ASSERT_TRUE(writer.WaitForMatched(1, kMatchTimeout));
  ASSERT_TRUE(reader.WaitForMatched(1, kMatchTimeout));
  for (int k = 0; k < kSent; ++k) {
    msg::ClockTick t;
    t.tick(k);
    ASSERT_TRUE(writer.Write(t));
  }
  const auto deadline = std::chrono::steady_clock::now() + kSampleTimeout;
  while (reader.counters().received < static_cast<std::uint64_t>(kSent) &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(milliseconds(5));
  }
  EXPECT_EQ(reader.counters().received, static_cast<std::uint64_t>(kSent));
  EXPECT_EQ(reader.counters().dropped, static_cast<std::uint64_t>(kSent) - kCapacity);
  for (int k = 0; k < static_cast<int>(kCapacity); ++k) {
    auto t = reader.Take(milliseconds(0));
    ASSERT_TRUE(t.has_value());
    EXPECT_EQ(t->tick(), k);
  }
  EXPECT_FALSE(reader.Take(milliseconds(1)).has_value());
}

TEST(TransportEndpoints, LateJoinerGetsTheLatestPlan) {
  tr::Participant actor(TestParticipant());
  tr::Writer<msg::Plan> writer(actor, TopicFor("late_plan"), tr::kStateWriterProfile);
  for (int index = 1; index <= 3; ++index) {
    msg::Plan plan;
    plan.index(index);
    ASSERT_TRUE(writer.Write(plan));
  }
  // GIVEN three plans published before anyone listened, WHEN a recorder joins, THEN it gets
  // them, the latest last.
  tr::Participant recorder(TestParticipant());
  tr::Reader<msg::Plan> reader(recorder, TopicFor("late_plan"), tr::kStateReaderProfile);
  int last = 0;
  for (int k = 0; k < 3; ++k) {
    auto plan = reader.Take(kSampleTimeout);
    ASSERT_TRUE(plan.has_value()) << "plan " << k + 1 << " of 3 missing";
    EXPECT_EQ(plan->index(), last + 1);
    last = plan->index();
  }
  EXPECT_EQ(last, 3);
}

TEST(TransportEndpoints, KeepAllBurstBeyondDefaultLimitsArrivesCompleteAndInOrder) {
  // Fast DDS's KEEP_ALL default keeps 400 samples per instance; the stream profiles raise it.
  constexpr int kSensors = 2, kPerSensor = 1000;
  tr::Participant a(TestParticipant()), b(TestParticipant());
  tr::Writer<msg::SensorCommand> writer(a, TopicFor("burst"), tr::kStreamWriterProfile);
  tr::Reader<msg::SensorCommand> reader(b, TopicFor("burst"), tr::kStreamReaderProfile);
  ASSERT_TRUE(writer.WaitForMatched(1, kMatchTimeout));
  ASSERT_TRUE(reader.WaitForMatched(1, kMatchTimeout));
  for (int k = 0; k < kPerSensor; ++k) {
    for (int id = 0; id < kSensors; ++id) ASSERT_TRUE(writer.Write(Command(id, k, 0, k, k)));
  }
  std::vector<int> next(kSensors, 0);
  for (int n = 0; n < kSensors * kPerSensor; ++n) {
    auto c = reader.Take(kSampleTimeout);
    ASSERT_TRUE(c.has_value()) << "only " << n << " of " << kSensors * kPerSensor << " arrived";
    ASSERT_GE(c->sensor_id(), 0);
    ASSERT_LT(c->sensor_id(), kSensors);
    EXPECT_EQ(c->issued_tick(), next[c->sensor_id()]++);
  }
  EXPECT_EQ(writer.failed(), 0u);
  EXPECT_EQ(reader.counters().dropped, 0u);
}

TEST(TransportEndpoints, WriterLivelinessIsSeenByTheReader) {
  tr::Participant a(TestParticipant()), b(TestParticipant());
  tr::Reader<msg::SensorReport> reader(b, TopicFor("liveliness"), tr::kStreamReaderProfile);
  {
    tr::Writer<msg::SensorReport> writer(a, TopicFor("liveliness"), tr::kStreamWriterProfile);
    ASSERT_TRUE(reader.WaitForMatched(1, kMatchTimeout));
    const auto deadline = std::chrono::steady_clock::now() + kSampleTimeout;
    while (reader.alive_writers() < 1 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(milliseconds(5));
    }
    EXPECT_EQ(reader.alive_writers(), 1);
  }
  // The writer is gone: it is unmatched and no longer counted alive.
  const auto deadline = std::chrono::steady_clock::now() + kSampleTimeout;
  while ((reader.matched() > 0 || reader.alive_writers() > 0) &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(milliseconds(5));
  }
  EXPECT_EQ(reader.matched(), 0);
  EXPECT_EQ(reader.alive_writers(), 0);
}

TEST(TransportEndpoints, MissionsOnOneDomainNeverMatchAndNameEachOther) {
  const std::string pid = std::to_string(getpid());
  const std::string mine = "test_a_" + pid, other = "test_b_" + pid;
  std::mutex mutex;
  std::vector<std::string> seen;
  tr::ParticipantOptions oa = TestParticipant();
  oa.mission = mine;
  oa.on_other_mission = [&](const std::string& id) {
    std::lock_guard<std::mutex> lock(mutex);
    seen.push_back(id);
  };
  tr::ParticipantOptions ob = TestParticipant(), oc = TestParticipant(), oany = TestParticipant();
  ob.mission = other;
  oc.mission = mine;
  oany.mission = tr::kAnyMission;
  tr::Participant a(oa), b(ob), c(oc), any(oany);
  tr::Writer<msg::ClockTick> writer(a, TopicFor("missions"), tr::kDurableWriterProfile);
  tr::Reader<msg::ClockTick> stranger(b, TopicFor("missions"), tr::kDurableReaderProfile);
  tr::Reader<msg::ClockTick> peer(c, TopicFor("missions"), tr::kDurableReaderProfile);
  tr::Reader<msg::ClockTick> watcher(any, TopicFor("missions"), tr::kDurableReaderProfile);
  // The same mission's reader and the any-mission reader match; the other mission's never does.
  ASSERT_TRUE(writer.WaitForMatched(2, kMatchTimeout));
  ASSERT_TRUE(peer.WaitForMatched(1, kMatchTimeout));
  ASSERT_TRUE(watcher.WaitForMatched(1, kMatchTimeout));
  msg::ClockTick s;
  s.tick(7);
  ASSERT_TRUE(writer.Write(s));
  ASSERT_TRUE(peer.Take(kSampleTimeout).has_value());
  ASSERT_TRUE(watcher.Take(kSampleTimeout).has_value());
  std::this_thread::sleep_for(milliseconds(500));
  EXPECT_EQ(writer.matched(), 2);
  EXPECT_EQ(stranger.matched(), 0);
  EXPECT_FALSE(stranger.Take(milliseconds(0)).has_value());
  // a names b's mission, once, and neither its own (c's) nor the any-mission participant's.
  const auto deadline = std::chrono::steady_clock::now() + kSampleTimeout;
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (!seen.empty() || std::chrono::steady_clock::now() > deadline) break;
    }
    std::this_thread::sleep_for(milliseconds(10));
  }
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(seen, std::vector<std::string>{other});
}

TEST(TransportEndpoints, BadMissionIdIsRefused) {
  for (const std::string& bad : {std::string(), std::string("a b"), std::string("ipas_*"),
                                 std::string("x?"), std::string(65, 'a')}) {
    tr::ParticipantOptions o = TestParticipant();
    o.mission = bad;
    EXPECT_THROW(tr::Participant p(o), std::invalid_argument) << "'" << bad << "'";
  }
}

}  // namespace
