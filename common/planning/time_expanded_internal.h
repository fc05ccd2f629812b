// Internals of the time-expanded planners, shared by their implementation files
// (time_expanded*.cc) and by no other code: the state records, the per-thread workspace, the
// validated problem in the planners' own layout, and the planners themselves. Every search runs
// on flat arrays in that workspace, reused from call to call, so a plan allocates nothing per
// state and, in the steady state, nothing at all.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "field/grid.h"
#include "planning/bucket_queue.h"
#include "planning/time_expanded.h"

namespace ipas::planning::time_expanded_detail {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Workspaces larger than this are released after the plan (e.g. Table 6.1 at D = 7), so one
// big problem does not pin hundreds of megabytes to a thread for its lifetime.
constexpr std::size_t kKeepBytes = std::size_t{96} << 20;

struct Node {
  double g;
  std::int32_t pred;   // predecessor state index, -1 for the start
  std::uint32_t mark;  // 2 gen: open; 2 gen + 1: closed; anything else: unseen in this search
};

// The best waiting state seen at (vertex, layer) in the duration-dependent A*: cost and the
// waiting steps taken there so far.
struct Stay {
  double g;
  std::int32_t waited;
  std::uint32_t mark;  // 2 gen: valid in this search
};

struct HeapItem {
  double f;
  std::int32_t state;
  std::int32_t layer;
  std::int64_t Tie() const { return state; }
};

// An open-list entry of the duration-dependent A*: an arrival state (waited < 0), or a waiting
// state at (vertex, layer) = `state` with its own cost g and waiting steps.
struct DurationItem {
  double f;
  double g;
  std::int32_t state;
  std::int32_t waited;
  std::int64_t Tie() const { return 2 * static_cast<std::int64_t>(state) + (waited >= 0); }
};

struct Workspace {
  std::vector<double> threat;         // layer-major copy: threat[j * n + v] = c(x_v, t_j)
  std::vector<std::int32_t> nbr;      // nbr[4 v + i], -1 where v has fewer than four
  std::vector<std::int32_t> to_goal;  // Manhattan steps from v to the goal
  std::vector<double> h;
  std::vector<Node> nodes;
  std::vector<Stay> stays;
  BucketQueue<HeapItem> heap;
  BucketQueue<DurationItem> duration_heap;
  std::vector<double> cost_a, cost_b, best;
  std::vector<std::int32_t> pred, pred_w, best_w;
  std::vector<double> wait_of_duration;
  std::uint32_t gen = 0;

  // Starts a search over `states` states: every node becomes unseen without touching memory.
  void BeginSearch(std::size_t states) {
    if (nodes.size() < states) nodes.resize(states, Node{0.0, -1, 0});
    if (gen >= 0x7ffffffeu) {
      for (Node& nd : nodes) nd.mark = 0;
      for (Stay& st : stays) st.mark = 0;
      gen = 0;
    }
    ++gen;
  }

  std::size_t Bytes() const {
    return threat.capacity() * sizeof(double) + nodes.capacity() * sizeof(Node) +
           stays.capacity() * sizeof(Stay) + heap.Capacity() * sizeof(HeapItem) +
           duration_heap.Capacity() * sizeof(DurationItem) +
           (cost_a.capacity() + cost_b.capacity() + best.capacity()) * sizeof(double) +
           (pred.capacity() + pred_w.capacity() + best_w.capacity()) * sizeof(std::int32_t);
  }

  void ReleaseIfLarge() {
    if (Bytes() <= kKeepBytes) return;
    *this = Workspace();
  }
};

// The validated problem in the planners' own layout.
struct Setup {
  int n = 0;         // N_G
  int n_layers = 0;  // |T|
  int start = 0, goal = 0;
  double alpha_m = 0.0;
  double min_threat = 0.0;
  double max_threat = 0.0;
  double max_wait = 0.0;  // the largest one-step waiting cost (for kDuration: the first step's)
  const WaitCost* wait = nullptr;
  bool allow_wait = true;
  const double* c = nullptr;
  const std::int32_t* nbr = nullptr;
  const std::int32_t* to_goal = nullptr;
};

// Defined in time_expanded_setup.cc.

// Checks the preconditions of PlanTimeExpanded and fills the layer-major tables. Negative wait
// costs are refused too: they would break the A* heuristics' consistency.
bool Prepare(const TimeExpandedProblem& p, Workspace& ws, Setup* s);

// Defined in time_expanded_pruning.cc.

// The local no-wait test (3.9) for waiting at k from layer j to j+1 with waiting cost alpha_w,
// then moving to neighbour l at j+2:
//   (3.9) alpha_w + c(x^k, t_{j+1}) + c(x^l, t_{j+2}) - c(x^l, t_{j+1}) >= 0
// holds when that wait is locally not beneficial. The names are the released code's
// (astar_tvc_wait_check.m): loose prunes the wait edge when it holds for any neighbour (the
// rule their Sec. 6.2.1 study ran), strict only when it holds for every neighbour.
enum class Prune { kNone, kLoose, kStrict };

bool WaitPruned(const Setup& s, Prune prune, int k, int j, double alpha_w);

// Defined in time_expanded_dp.cc: the exact layer-by-layer programme for waiting costs that do
// not depend on the waiting duration (and for every policy without waiting).
TimedPath DynamicProgramme(const Setup& s, Workspace& ws);

// Defined in time_expanded_astar.cc: A* with either heuristic for waiting costs that do not
// depend on the waiting duration; the heuristic table and the open list's bucket width, which
// the duration-dependent A* uses too.
enum class Heuristic { kManhattan, kEuclidean };

void FillHeuristic(const Setup& s, const field::Grid& grid, Heuristic kind, Workspace& ws);
double QueueWidth(const Setup& s);
TimedPath AStar(const Setup& s, Workspace& ws, Prune prune);

// Defined in time_expanded_durations.cc: the exact programme and A* for duration-dependent
// waiting costs.
TimedPath DynamicProgrammeDuration(const Setup& s, Workspace& ws);
TimedPath AStarDuration(const Setup& s, Workspace& ws, Prune prune);

}  // namespace ipas::planning::time_expanded_detail
