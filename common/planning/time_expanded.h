// Planners on the time-expanded graph G x T of Sec. 3.3: every edge advances time by
// one step t_step, so the product graph is a DAG. Exact layer-by-layer dynamic programme with
// and without waiting (the reference), A* with admissible heuristics, and the local no-wait
// pruning (3.9) in the released code's loose and strict forms, an approximation whose loss is
// reported.
// Pure: depends on the grid and Eigen only; no estimation, no DDS.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "field/grid.h"
#include "planning/graph_search.h"

namespace ipas::planning {

// Waiting-cost policies of Fig. 3.1: the alpha_w term of (3.2) for one waiting step that ends
// at `layer`, at `vertex`, being the `waited`-th consecutive waiting step there (1-based).
struct WaitCost {
  enum class Kind {
    kConstant,  // alpha_w                                   (Fig. 3.1a)
    kLocation,  // per_vertex[vertex]                        (location-dependent)
    kTime,      // per_layer[layer]                          (time-dependent, Fig. 3.1b)
    kDuration,  // alpha_w * shape(waited)                   (duration-dependent, Fig. 3.1c/d)
  };
  enum class Shape {
    kLinear,   // shape(tau) = tau
    kConcave,  // shape(tau) = sqrt(tau)   (parking rates that level off)
    kConvex,   // shape(tau) = tau^2       (exposure risk that compounds)
  };
  Kind kind = Kind::kConstant;
  double alpha_w = 0.05;
  Eigen::VectorXd per_vertex;     // kLocation: size N_G
  std::vector<double> per_layer;  // kTime: size n_layers
  Shape shape = Shape::kLinear;   // kDuration

  double Cost(int vertex, int layer, int waited) const;
};

struct TimeExpandedProblem {
  const field::Grid* grid = nullptr;
  // threat(j, v) = c(x_v, t_j) for layers j = 0..n_layers-1, t_j = t_0 + j t_step. Layer 0 is
  // the start time; the vehicle is at `start` at layer 0 and must reach `goal` by the last layer.
  const Eigen::MatrixXd* threat = nullptr;
  int start = 0;
  int goal = 0;
  double alpha_m = 0.0;  // (3.2) moving cost
  WaitCost wait;         // (3.2) waiting cost policy
  bool allow_wait = true;
};

enum class TimedPlanner {
  kDynamicProgramme,  // exact, layer by layer over the whole DAG (reference)
  kAStar,             // exact, A* on G x T with heuristic Manhattan steps x (alpha_m + min threat)
  kAStarEuclidean,    // exact, A* with (3.3): alpha_m x Euclidean distance / delta
  kPrunedLoose,       // A* that never waits at a vertex where (3.9) holds for some neighbour
  kPrunedStrict,      // A* that only stops waiting where (3.9) holds for every neighbour
};

struct TimedPath {
  PlannerStatus status = PlannerStatus::kInvalidInput;
  std::vector<int> vertices;  // vertices[j] = position at layer j, j = 0..arrival_layer
  int arrival_layer = -1;
  double cost = 0.0;      // sum_{j=1..arrival} g((v_{j-1}, v_j), t_j), (3.2)
  long expanded = 0;      // space-time states expanded
  int waits = 0;          // waiting steps in the path
};

// Cost of a given space-time path under (3.2) (used by the referee and the tests).
double TimedPathCost(const TimeExpandedProblem& problem, const std::vector<int>& vertices);

// Preconditions: threat non-negative and finite, start/goal on the grid. With allow_wait
// false every planner searches no-wait paths (3.4). Returns kNoPathInWindow when the goal
// cannot be reached by the last layer.
TimedPath PlanTimeExpanded(const TimeExpandedProblem& problem, TimedPlanner planner);

}  // namespace ipas::planning
