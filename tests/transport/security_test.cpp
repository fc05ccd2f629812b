// DDS-Security in the transport (docs/RELIABILITY.md, Security cases tried): credentials from
// tools/make_security reach Fast DDS's built-in plugins, access control refuses locally what a role
// may not do, and a missing credential file is named. Needs openssl (skipped with a message when it
// is missing).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "transport/participant.h"
#include "transport/reader.h"
#include "transport/writer.h"

#ifndef IPAS_TEST_DOMAIN
#define IPAS_TEST_DOMAIN 125
#endif

namespace ipas::transport {
namespace {

const std::string& CredDir() {
  static const std::string dir = [] {
    const std::string d = ::testing::TempDir() + "/ipas_security_test_creds";
    const std::string cmd = "rm -rf '" + d + "' && '" IPAS_SOURCE_DIR "/tools/make_security' '" +
                            d + "' --sensors 2 >/dev/null";
    return std::system(cmd.c_str()) == 0 ? d : std::string();
  }();
  return dir;
}

bool HaveOpenssl() { return std::system("command -v openssl >/dev/null 2>&1") == 0; }

#define REQUIRE_CREDS()                                                            \
  do {                                                                             \
    if (!HaveOpenssl()) GTEST_SKIP() << "openssl is not installed: no credentials"; \
    ASSERT_FALSE(CredDir().empty()) << "tools/make_security failed";               \
  } while (0)

ParticipantOptions Options(const std::string& role) {
  ParticipantOptions po;
  po.domain_id = IPAS_TEST_DOMAIN;
  po.security = SecurityFilesFor(CredDir(), role);
  return po;
}

template <class F>
std::string Refusal(F f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Security, EachRoleMayOnlyWhatItsPermissionsAllow) {
  REQUIRE_CREDS();
  Participant sensor(Options("sensor_0"));
  // Allowed: its report, its own truth, the clock and the commands.
  Writer<msg::SensorReport> report(sensor, kSensorReportTopic, kStreamWriterProfile);
  Reader<msg::TruthSample> own(sensor, TruthSampleTopic(0), kStreamReaderProfile);
  Reader<msg::ActorTickDone> done(sensor, kActorTickDoneTopic, kStreamReaderProfile);
  Reader<msg::ClockTick> clock(sensor, kClockTickTopic, kStreamReaderProfile);
  // Refused locally: writing commands, the clock or truth; reading another sensor's truth.
  EXPECT_NE(Refusal([&] { Writer<msg::ActorTickDone> w(sensor, kActorTickDoneTopic, kStreamWriterProfile); })
                .find("cannot create a DataWriter on topic 'ipas/actor_tick_done'"),
            std::string::npos);
  EXPECT_NE(Refusal([&] { Writer<msg::ClockTick> w(sensor, kClockTickTopic, kStreamWriterProfile); }), "");
  EXPECT_NE(Refusal([&] { Writer<msg::TruthSample> w(sensor, TruthSampleTopic(0), kStreamWriterProfile); }), "");
  EXPECT_NE(Refusal([&] { Reader<msg::TruthSample> r(sensor, TruthSampleTopic(1), kStreamReaderProfile); }), "");
  EXPECT_NE(Refusal([&] { Writer<msg::Plan> w(sensor, kPlanTopic, kStreamWriterProfile); }), "");

  Participant actor(Options("actor"));
  Writer<msg::ActorTickDone> cmd(actor, kActorTickDoneTopic, kStreamWriterProfile);
  Writer<msg::Plan> plan(actor, kPlanTopic, kStreamWriterProfile);
  Reader<msg::SensorReport> reports(actor, kSensorReportTopic, kStreamReaderProfile);
  // The actor never reads the truth.
  EXPECT_NE(Refusal([&] { Reader<msg::TruthSample> r(actor, TruthSampleTopic(0), kStreamReaderProfile); }), "");
  EXPECT_NE(Refusal([&] { Writer<msg::ClockTick> w(actor, kClockTickTopic, kStreamWriterProfile); }), "");

  Participant monitor(Options("monitor"));
  Reader<msg::Plan> mplan(monitor, kPlanTopic, kStreamReaderProfile);
  Reader<msg::ActorTickDone> mdone(monitor, kActorTickDoneTopic, kStreamReaderProfile);
  // Monitors only read.
  EXPECT_NE(Refusal([&] { Writer<msg::ActorTickDone> w(monitor, kActorTickDoneTopic, kStreamWriterProfile); }), "");
  EXPECT_NE(Refusal([&] { Writer<msg::Plan> w(monitor, kPlanTopic, kStreamWriterProfile); }), "");
  EXPECT_NE(Refusal([&] { Reader<msg::SensorReport> r(monitor, kSensorReportTopic, kStreamReaderProfile); }), "");

  // Authenticated peers match: the actor's command writer reaches the sensor and the monitor.
  EXPECT_TRUE(cmd.WaitForMatched(2, std::chrono::seconds(10))) << cmd.matched();
  EXPECT_TRUE(report.WaitForMatched(1, std::chrono::seconds(10)));
  msg::ActorTickDone d;
  d.tick(7);
  ASSERT_TRUE(cmd.Write(d));
  const auto got = done.Take(std::chrono::seconds(5));
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->tick(), 7);
}

TEST(Security, UnauthenticatedParticipantsNeverMatch) {
  REQUIRE_CREDS();
  Participant actor(Options("actor"));
  Writer<msg::ActorTickDone> cmd(actor, kActorTickDoneTopic, kStreamWriterProfile);
  Participant sensor(Options("sensor_1"));
  Reader<msg::ActorTickDone> sensor_r(sensor, kActorTickDoneTopic, kStreamReaderProfile);
  ParticipantOptions plain;
  plain.domain_id = IPAS_TEST_DOMAIN;
  Participant intruder(plain);
  Reader<msg::ActorTickDone> r(intruder, kActorTickDoneTopic, kStreamReaderProfile);
  Writer<msg::ActorTickDone> w(intruder, kActorTickDoneTopic, kStreamWriterProfile);
  ASSERT_TRUE(cmd.WaitForMatched(1, std::chrono::seconds(10)));
  ASSERT_TRUE(r.WaitForMatched(1, std::chrono::seconds(10)));  // its own writer, nothing else
  std::this_thread::sleep_for(std::chrono::seconds(2));
  EXPECT_EQ(cmd.matched(), 1);       // the sensor only
  EXPECT_EQ(sensor_r.matched(), 1);  // the actor only
  EXPECT_EQ(r.matched(), 1);
  EXPECT_EQ(w.matched(), 1);
  msg::ActorTickDone forged;
  forged.tick(666);
  forged.done(true);
  ASSERT_TRUE(w.Write(forged));
  msg::ActorTickDone real;
  real.tick(5);
  ASSERT_TRUE(cmd.Write(real));
  const auto got = sensor_r.Take(std::chrono::seconds(5));
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->tick(), 5);
  EXPECT_FALSE(sensor_r.Take(std::chrono::milliseconds(500)).has_value());  // never the forged one
  const auto seen = r.Take(std::chrono::seconds(2));
  ASSERT_TRUE(seen.has_value());
  EXPECT_EQ(seen->tick(), 666);  // its own
  EXPECT_FALSE(r.Take(std::chrono::milliseconds(500)).has_value());  // never the actor's
}

TEST(Security, MissingCredentialFileIsNamed) {
  REQUIRE_CREDS();
  ParticipantOptions po = Options("sensor_7");  // no such role was made
  const std::string msg = Refusal([&] { Participant p(po); });
  EXPECT_NE(msg.find("identity certificate file '" + CredDir() + "/sensor_7/cert.pem'"),
            std::string::npos)
      << msg;
  po = Options("actor");
  po.security.permissions = CredDir() + "/sensor_0/permissions.p7s";  // another subject's
  const std::string mismatch = Refusal([&] { Participant p(po); });
  EXPECT_NE(mismatch.find("DDS-Security"), std::string::npos) << mismatch;
  EXPECT_NE(mismatch.find("sensor_0/permissions.p7s"), std::string::npos) << mismatch;
}

}  // namespace
}  // namespace ipas::transport
