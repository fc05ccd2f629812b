// Sensor-to-target assignment against brute force over every injective map of tasks to agents
// (n_agents <= 7), with integer costs (many ties) and real ones: min_total's total and
// min_max's bottleneck (and its total among the bottleneck-optimal ones) are the optimum's;
// nearest follows its rule; index is the identity.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <set>

#include "planning/assignment.h"
#include "util/rng.h"

namespace ipas::planning {
namespace {

struct Best {
  double total = std::numeric_limits<double>::infinity();
  double bottleneck = std::numeric_limits<double>::infinity();
  double total_at_bottleneck = std::numeric_limits<double>::infinity();
  long maps = 0;
};

// Every injective map of the tasks into the agents: the ordered choices of cols() agents.
Best BruteForce(const Eigen::MatrixXd& c) {
  const int agents = static_cast<int>(c.rows()), tasks = static_cast<int>(c.cols());
  std::vector<int> order(agents);
  std::iota(order.begin(), order.end(), 0);
  std::set<std::vector<int>> seen;
  Best b;
  do {
    std::vector<int> map(order.begin(), order.begin() + tasks);
    if (!seen.insert(map).second) continue;
    ++b.maps;
    const double total = AssignmentTotal(c, map), worst = AssignmentMax(c, map);
    b.total = std::min(b.total, total);
    if (worst < b.bottleneck) {
      b.bottleneck = worst;
      b.total_at_bottleneck = total;
    } else if (worst == b.bottleneck) {
      b.total_at_bottleneck = std::min(b.total_at_bottleneck, total);
    }
  } while (std::next_permutation(order.begin(), order.end()));
  return b;
}

void ExpectInjective(const std::vector<int>& map, int agents) {
  std::set<int> used;
  for (int a : map) {
    ASSERT_GE(a, 0);
    ASSERT_LT(a, agents);
    EXPECT_TRUE(used.insert(a).second) << "agent " << a << " serves two tasks";
  }
}

TEST(Assignment, ExactRulesEqualBruteForceOnRandomInstances) {
  util::Rng rng(7);
  int instances = 0;
  for (int agents = 1; agents <= 7; ++agents) {
    for (int tasks = 0; tasks <= agents; ++tasks) {
      for (int rep = 0; rep < 12; ++rep) {
        Eigen::MatrixXd c(agents, tasks);
        const bool integer = rep % 2 == 0;  // grid steps: ties everywhere
        for (int a = 0; a < agents; ++a)
          for (int t = 0; t < tasks; ++t)
            c(a, t) = integer ? static_cast<double>(rng.Below(6)) : rng.Uniform(0.0, 10.0);
        const Best b = BruteForce(c);
        const std::vector<int> total = Assign(c, AssignmentRule::kMinTotal);
        const std::vector<int> bottleneck = Assign(c, AssignmentRule::kMinMax);
        ASSERT_EQ(total.size(), static_cast<std::size_t>(tasks));
        ASSERT_EQ(bottleneck.size(), static_cast<std::size_t>(tasks));
        ExpectInjective(total, agents);
        ExpectInjective(bottleneck, agents);
        if (tasks > 0) {
          EXPECT_NEAR(AssignmentTotal(c, total), b.total, 1e-9) << agents << "x" << tasks;
          EXPECT_EQ(AssignmentMax(c, bottleneck), b.bottleneck) << agents << "x" << tasks;
          EXPECT_NEAR(AssignmentTotal(c, bottleneck), b.total_at_bottleneck, 1e-9);
          // The bottleneck rule never beats the total rule on the total, nor loses on the max.
          EXPECT_GE(AssignmentTotal(c, bottleneck), AssignmentTotal(c, total) - 1e-9);
          EXPECT_LE(AssignmentMax(c, bottleneck), AssignmentMax(c, total));
        }
        ++instances;
      }
    }
  }
  EXPECT_EQ(instances, 12 * (2 + 3 + 4 + 5 + 6 + 7 + 8));
}

TEST(Assignment, NearestGivesEachTaskInTurnTheCheapestFreeAgent) {
  util::Rng rng(3);
  for (int rep = 0; rep < 50; ++rep) {
    const int agents = 1 + static_cast<int>(rng.Below(7));
    const int tasks = static_cast<int>(rng.Below(agents + 1));
    Eigen::MatrixXd c(agents, tasks);
    for (int a = 0; a < agents; ++a)
      for (int t = 0; t < tasks; ++t) c(a, t) = static_cast<double>(rng.Below(5));
    const std::vector<int> map = Assign(c, AssignmentRule::kNearest);
    ExpectInjective(map, agents);
    std::set<int> taken;
    for (int t = 0; t < tasks; ++t) {
      for (int a = 0; a < agents; ++a) {
        if (taken.count(a)) continue;
        EXPECT_LE(c(map[t], t), c(a, t)) << "task " << t;
        if (c(a, t) == c(map[t], t)) EXPECT_LE(map[t], a) << "ties go to the lower index";
      }
      taken.insert(map[t]);
    }
  }
}

TEST(Assignment, TheRulesDifferWhereTheyShould) {
  // Two sensors, two targets: sensor 0 is next to both, sensor 1 far from target 0.
  //            target 0  target 1
  Eigen::MatrixXd c(2, 2);
  c << 1.0, 2.0,   // sensor 0
      10.0, 3.0;   // sensor 1
  EXPECT_EQ(Assign(c, AssignmentRule::kIndex), (std::vector<int>{0, 1}));
  EXPECT_EQ(Assign(c, AssignmentRule::kNearest), (std::vector<int>{0, 1}));
  EXPECT_EQ(Assign(c, AssignmentRule::kMinTotal), (std::vector<int>{0, 1}));  // 4 < 12
  // Greedy in task order is not optimal: target 0 takes sensor 0 (1) and leaves target 1 a far
  // sensor (9, sensor 1 by the lower index); the optimum sends sensor 2 to target 0 and sensor 0
  // to target 1 (2 + 3 = 5 < 1 + 9).
  Eigen::MatrixXd g(3, 2);
  g << 1.0, 3.0,
      9.0, 9.0,
      2.0, 9.0;
  EXPECT_EQ(Assign(g, AssignmentRule::kNearest), (std::vector<int>{0, 1}));
  EXPECT_EQ(Assign(g, AssignmentRule::kMinTotal), (std::vector<int>{2, 0}));
  // Total against bottleneck: {0->t0, 1->t1} costs 0 + 10 (total 10, max 10); {1->t0, 0->t1}
  // 6 + 6 (total 12, max 6).
  Eigen::MatrixXd b(2, 2);
  b << 0.0, 6.0,
      6.0, 10.0;
  EXPECT_EQ(Assign(b, AssignmentRule::kMinTotal), (std::vector<int>{0, 1}));
  EXPECT_EQ(Assign(b, AssignmentRule::kMinMax), (std::vector<int>{1, 0}));
  EXPECT_STREQ(AssignmentName(AssignmentRule::kMinMax), "min_max");
}

}  // namespace
}  // namespace ipas::planning
