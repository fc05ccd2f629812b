// The actor's checkpoint: its JSON form (bit exact, -0.0 and denormals included), its digest,
// the refusal of a tampered or malformed checkpoint, and CompareCheckpoints' first difference.
#include "actor_journal_support.h"

namespace ipas {
namespace {

using namespace test_support;

TEST(ActorJournal, CheckpointJsonRoundTripIsBitExact) {
  const ActorCheckpoint c = AwkwardCheckpoint();
  // Through text, as the state file holds it.
  const std::string text = CheckpointToJson(c).dump();
  const ActorCheckpoint back = CheckpointFromJson(nlohmann::json::parse(text));
  ExpectSameCheckpoint(c, back);
  EXPECT_TRUE(std::signbit(back.theta(2)));        // -0.0 keeps its sign
  EXPECT_TRUE(std::signbit(back.covariance(2, 0)));
  EXPECT_EQ(back.theta(3), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(back.covariance(0, 1), 0.30000000000000004);
  // The JSON holds the covariance row by row: (0, 1) and (1, 0) are not mixed up.
  EXPECT_EQ(Bits(back.covariance(1, 2)), Bits(std::nextafter(1.0, 2.0)));
  EXPECT_EQ(Bits(back.covariance(0, 2)), Bits(-1e-300));
  EXPECT_EQ(CompareCheckpoints(c, back), "");
  EXPECT_EQ(CheckpointDigest(c), CheckpointDigest(back));
  // And a second round gives the same document.
  EXPECT_EQ(CheckpointToJson(back).dump(), text);
}

TEST(ActorJournal, DigestIsOfTheBitsSoMinusZeroIsNotZero) {
  // The digest and CompareCheckpoints are both bit for bit: -0.0 and 0.0 are different states
  // (they are equal numbers, but a replay that flips a sign bit did not reproduce the state).
  ActorCheckpoint plus = AwkwardCheckpoint(), minus = AwkwardCheckpoint();
  plus.theta(2) = 0.0;
  ASSERT_TRUE(std::signbit(minus.theta(2)));
  EXPECT_NE(CheckpointDigest(plus), CheckpointDigest(minus));
  EXPECT_EQ(CompareCheckpoints(plus, minus), "the estimate differs");
  // Each survives the JSON round trip with its own sign (so its own digest checks).
  for (const ActorCheckpoint* c : {&plus, &minus}) {
    const ActorCheckpoint back = CheckpointFromJson(nlohmann::json::parse(CheckpointToJson(*c).dump()));
    EXPECT_EQ(std::signbit(back.theta(2)), std::signbit(c->theta(2)));
    EXPECT_EQ(CheckpointDigest(back), CheckpointDigest(*c));
  }
  // Deterministic, and the sensors' numbers are part of it.
  ActorCheckpoint a, b;
  EXPECT_EQ(CheckpointDigest(a), CheckpointDigest(b));
  b.last_seq = {0};
  EXPECT_NE(CheckpointDigest(a), CheckpointDigest(b));
}

TEST(ActorJournal, CheckpointOfARealActorRoundTrips) {
  Fixture f;
  const Driven d = Drive(f, 90);  // past the first plan (tick 24) and its reconfiguration
  ASSERT_GE(d.last.n_plans, 1);
  ASSERT_EQ(d.last.theta.size(), f.problem->basis.size());
  const ActorCheckpoint back =
      CheckpointFromJson(nlohmann::json::parse(CheckpointToJson(d.last).dump()));
  ExpectSameCheckpoint(d.last, back);
  EXPECT_EQ(CompareCheckpoints(d.last, back), "");
}

TEST(ActorJournal, TamperedCheckpointsAreRefused) {
  const ActorCheckpoint c = AwkwardCheckpoint();
  const nlohmann::json good = CheckpointToJson(c);
  ASSERT_NO_THROW(CheckpointFromJson(good));
  using Edit = void (*)(nlohmann::json&);
  const std::pair<const char*, Edit> edits[] = {
      {"covariance entry", [](nlohmann::json& j) { j["covariance"][1][0] = 0.3; }},
      {"covariance sign", [](nlohmann::json& j) { j["covariance"][2][0] = 0.0; }},
      {"theta one ulp",
       [](nlohmann::json& j) { j["theta_hat"][0] = std::nextafter(0.1 + 0.2, 1.0); }},
      {"tick", [](nlohmann::json& j) { j["tick"] = 322; }},
      {"iteration", [](nlohmann::json& j) { j["l"] = 5; }},
      {"plan_final", [](nlohmann::json& j) { j["plan_final"] = false; }},
      {"done", [](nlohmann::json& j) { j["done"] = true; }},
      {"position", [](nlohmann::json& j) { j["position"] = 58; }},
      {"plans", [](nlohmann::json& j) { j["plans"] = 2; }},
      {"measurements", [](nlohmann::json& j) { j["measurements_applied"] = 611; }},
      {"dropped", [](nlohmann::json& j) { j["dropped_reports"] = 0; }},
      {"command", [](nlohmann::json& j) { j["pending_commands"][0][3] = 401; }},
      {"command gone", [](nlohmann::json& j) { j["pending_commands"].erase(1); }},
      {"last seq", [](nlohmann::json& j) { j["last_report_seq"][2] = 16; }},
      {"alive", [](nlohmann::json& j) { j["alive"][1] = 1; }},
      {"digest", [](nlohmann::json& j) { j["digest"] = "0123456789abcdef"; }},
  };
  for (const auto& [what, edit] : edits) {
    nlohmann::json j = good;
    edit(j);
    const std::string e = ErrorOf([&] { CheckpointFromJson(j); });
    EXPECT_NE(e.find("digest does not match"), std::string::npos) << what << ": " << e;
  }
  // Malformed documents: named, as runtime_error.
  const std::pair<const char*, Edit> malformed[] = {
      {"no theta", [](nlohmann::json& j) { j.erase("theta_hat"); }},
      {"tick text", [](nlohmann::json& j) { j["tick"] = "321"; }},
      {"digest not hex", [](nlohmann::json& j) { j["digest"] = "xyz"; }},
      {"digest upper case", [](nlohmann::json& j) {
         std::string d = j["digest"].get<std::string>();
         std::transform(d.begin(), d.end(), d.begin(), ::toupper);
         if (d == j["digest"].get<std::string>()) d = "X" + d.substr(1);
         j["digest"] = d;
       }},
      {"short covariance row", [](nlohmann::json& j) { j["covariance"][1].erase(2); }},
      {"covariance null", [](nlohmann::json& j) { j["covariance"][0][0] = nullptr; }},
  };
  for (const auto& [what, edit] : malformed) {
    nlohmann::json j = good;
    edit(j);
    EXPECT_THROW(CheckpointFromJson(j), std::runtime_error) << what;
  }
  EXPECT_NE(ErrorOf([&] {
              nlohmann::json j = good;
              j["covariance"][1].erase(2);
              CheckpointFromJson(j);
            }).find("covariance row 1 has 2 entries, not 3"),
            std::string::npos);
}

TEST(ActorJournal, CompareCheckpointsNamesTheFirstDifference) {
  const ActorCheckpoint want = AwkwardCheckpoint();
  EXPECT_EQ(CompareCheckpoints(want, want), "");
  using Edit = void (*)(ActorCheckpoint&);
  struct Case {
    const char* expect;
    Edit edit;
  };
  const Case cases[] = {
      {"tick 322, checkpoint 321", [](ActorCheckpoint& c) { c.tick = 322; }},
      {"iteration l 3, checkpoint 4", [](ActorCheckpoint& c) { c.l = 3; }},
      {"plan_final 0, checkpoint 1", [](ActorCheckpoint& c) { c.plan_final = false; }},
      {"plan_fail 1, checkpoint 0", [](ActorCheckpoint& c) { c.plan_fail = true; }},
      {"position 0, checkpoint 57", [](ActorCheckpoint& c) { c.position = 0; }},
      {"plans 4, checkpoint 3", [](ActorCheckpoint& c) { c.n_plans = 4; }},
      {"measurements applied 610, checkpoint 612",
       [](ActorCheckpoint& c) { c.measurements_applied = 610; }},
      {"dropped reports 3, checkpoint 2", [](ActorCheckpoint& c) { c.dropped_reports = 3; }},
      {"done 1, checkpoint 0", [](ActorCheckpoint& c) { c.done = true; }},
      {"commands 1, checkpoint 2", [](ActorCheckpoint& c) { c.commands.pop_back(); }},
      {"the estimate differs", [](ActorCheckpoint& c) { c.theta(6) = std::nextafter(c.theta(6), 0.0); }},
      {"the estimate differs", [](ActorCheckpoint& c) { c.theta.conservativeResize(6); }},
      {"the covariance differs", [](ActorCheckpoint& c) { c.covariance(2, 2) = 1e307; }},
      {"the covariance differs", [](ActorCheckpoint& c) { c.covariance(0, 0) = -c.covariance(0, 0); }},
      // Same 9 numbers, another shape.
      {"the covariance differs", [](ActorCheckpoint& c) { c.covariance.resize(1, 9); c.covariance.setZero(); }},
      {"command 1 differs", [](ActorCheckpoint& c) { c.commands[1].issued_tick = 361; }},
      {"command 0 differs", [](ActorCheckpoint& c) { c.commands[0].target_vertex = 211; }},
      {"the sensors' last report numbers differ", [](ActorCheckpoint& c) { c.last_seq[0] = 319; }},
      {"the sensors' last report numbers differ", [](ActorCheckpoint& c) { c.last_seq.push_back(0); }},
      {"the membership differs", [](ActorCheckpoint& c) { c.alive[1] = true; }},
      // Several differences: the first in the order above.
      {"iteration l 9, checkpoint 4",
       [](ActorCheckpoint& c) { c.l = 9; c.alive[0] = false; c.theta(0) = 1.0; }},
      {"the estimate differs", [](ActorCheckpoint& c) { c.theta(0) = 1.0; c.last_seq[0] = 0; }},
      {"command 0 differs",
       [](ActorCheckpoint& c) { c.commands[0].sensor_id = 0; c.alive[0] = false; }},
  };
  for (const Case& k : cases) {
    ActorCheckpoint got = want;
    k.edit(got);
    EXPECT_EQ(CompareCheckpoints(want, got), k.expect);
    // A state CompareCheckpoints tells apart, the digest tells apart (equal shape assumed).
    if (got.covariance.rows() == want.covariance.rows() && got.theta.size() == want.theta.size()) {
      EXPECT_NE(CheckpointDigest(want), CheckpointDigest(got)) << k.expect;
    }
  }
}

}  // namespace
}  // namespace ipas
