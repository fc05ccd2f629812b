#include "mission/truth.h"

#include <utility>

#include "ipas/static_nodes.h"

namespace ipas::mission {

namespace {

class IpastTruth final : public Truth {
 public:
  explicit IpastTruth(const MissionSetup& m)
      : m_(m), field_(*m.problem, m.dynamics, m.theta0, m.seed) {}
  double Threat(int v) const override { return field_.TrueThreat(v); }
  void Advance() override { field_.Advance(); }
  RefereeScores Score(std::vector<PlanRecord> plans) override {
    RefereeScores out;
    out.ipast.plans = std::move(plans);
    ScoreIpastMission(m_.ipast_setup(), m_.ipast, field_, out.ipast);
    out.ipast.plans.clear();
    return out;
  }
  const FieldNode* field() const override { return &field_; }

 private:
  const MissionSetup& m_;
  FieldNode field_;
};

class StaticTruth final : public Truth {
 public:
  explicit StaticTruth(const MissionSetup& m)
      : truth_(*m.problem, m.theta0, m.seed), problem_(*m.problem) {}
  double Threat(int v) const override { return truth_.c_true()[v]; }
  void Advance() override {}
  RefereeScores Score(std::vector<PlanRecord> plans) override {
    RefereeScores out;
    StaticMissionResult& res = out.stat;
    res.true_optimum = StaticTrueOptimum(problem_, truth_.c_true());
    const double optimum = planning::PathCost(truth_.c_true(), res.true_optimum.path);
    for (const PlanRecord& p : plans)
      res.scores.push_back(ScorePath(truth_.c_true(), p.vertices, optimum));
    if (!res.scores.empty()) res.final_score = res.scores.back();
    return out;
  }

 private:
  StaticFieldOracle truth_;
  const StaticProblem& problem_;
};

}  // namespace

std::unique_ptr<Truth> MakeTruth(const MissionSetup& m) {
  if (m.is_static) return std::make_unique<StaticTruth>(m);
  return std::make_unique<IpastTruth>(m);
}

}  // namespace ipas::mission
