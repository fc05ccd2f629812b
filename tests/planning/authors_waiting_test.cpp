// The Sec. 6.2.1 field and planners against the authors' released code: fields drawn by their
// study script in Octave (tools/compare_authors_waiting), exported with their sampled values
// and their planners' costs. ipas rebuilds each field from the coefficients alone.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "field/grid.h"
#include "field/moving_peaks.h"
#include "field/released_study_record.h"
#include "planning/no_wait_graph.h"
#include "planning/time_expanded.h"

namespace ipas::planning {
namespace {

constexpr double kValueTol = 1e-9;
constexpr double kCostRelTol = 1e-9;
// Their script's settings: 40 x 40 grid on [-10, 10]^2, speed 1, t_step = spacing, t in
// 0:t_step:100 (196 layers).
constexpr int kNr = 40;
constexpr double kHalfWidth = 10.0, kTFinal = 100.0;
constexpr int kLayers = 196;

std::vector<std::string> Fixtures() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(
           std::string(IPAS_SOURCE_DIR) + "/tests/planning/fixtures/authors_waiting"))
    if (e.path().extension() == ".txt") out.push_back(e.path().string());
  return out;
}

void ExpectRelNear(double ours, double theirs, const std::string& what) {
  EXPECT_NEAR(ours, theirs, kCostRelTol * theirs) << what;
}

TEST(AuthorsWaitingFields, RebuiltFieldsAndPlansEqualTheAuthorsCode) {
  const std::vector<std::string> files = Fixtures();
  ASSERT_GE(files.size(), 3u);
  const field::Grid grid(kNr, -kHalfWidth, kHalfWidth);
  const double t_step = grid.delta();  // their costs are t_step times the (3.2) cost
  int waiting_helps = 0;
  for (const std::string& path : files) {
    const field::ReleasedStudyRecord r = field::ReadReleasedStudyRecord(path);
    Eigen::MatrixXd c = field::MovingPeaksField::ReleasedStudy(r.initial, r.final, kTFinal)
                            .Sample(grid, 0.0, t_step, kLayers);
    field::RescaleTo(c, r.Number("min_assigned"), r.Number("max_assigned"));
    ASSERT_GT(r.values.size(), 100u) << path;
    for (const auto& v : r.values)
      ASSERT_NEAR(c(v.layer, v.vertex), v.c, kValueTol) << path << " layer " << v.layer
                                                        << " vertex " << v.vertex;

    TimeExpandedProblem p;
    p.grid = &grid;
    p.threat = &c;
    p.start = 0;                  // (-10, -10)
    p.goal = grid.size() - 1;     // (10, 10)
    p.alpha_m = r.Number("move_weight");
    p.wait.alpha_w = r.Number("wait_weight");
    const TimedPath exact = PlanTimeExpanded(p, TimedPlanner::kDynamicProgramme);
    const TimedPath loose = PlanTimeExpanded(p, TimedPlanner::kPrunedLoose);
    const TimedPath nowait = PlanNoWaitOnGraph(p);
    ASSERT_EQ(exact.status, PlannerStatus::kExactSolution) << path;
    ExpectRelNear(nowait.cost * t_step, r.Number("cost_nowait"), path + " no-wait (astar_tvc)");
    ExpectRelNear(exact.cost * t_step, r.Number("cost_wait"), path + " exhaustive waiting A*");
    ExpectRelNear(loose.cost * t_step, r.Number("cost_wait_loose"), path + " loose check");
    EXPECT_EQ(exact.waits, static_cast<int>(r.Number("waits"))) << path;
    waiting_helps += r.Number("cost_nowait") > r.Number("cost_wait") * (1 + kCostRelTol);
  }
  // The fixture holds fields where waiting pays as well as fields where it does not.
  EXPECT_GT(waiting_helps, 0);
  EXPECT_LT(waiting_helps, static_cast<int>(files.size()));
}

}  // namespace
}  // namespace ipas::planning
