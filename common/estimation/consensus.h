// Decentralized estimation over a sensor network (Sec. 7.5): communication graphs,
// average-consensus weights, and node-level cores of the information-weighted consensus filter
// (ICF), the Kalman-consensus filter (KCF), local filters (no communication) and the centralized
// information-form reference. Pure Eigen; no planning, no DDS, no threads.
//
// Every node core takes its inputs through plain calls and produces its outgoing message as a
// value, so the in-process drivers below and a distributed engine are two drivers of the same
// cores. A node always combines its neighbours' messages in ascending neighbour id (it sorts
// them), so the floating-point result does not depend on arrival order: a distributed run equals
// the in-process run bit for bit when both deliver the same messages.
//
// All filters use the full measurement rows (the KalmanUpdate::kFullRow convention of kalman.h),
// not the T-matrix update: a node cannot know which bases the other sensors were placed for.
// Conventions as kalman.h: Theta_0 = 0, P_0 = lambda_0 I, and a filter step is Predict() then an
// update; at construction the state is (Theta_0, P_0), so the first Predict() maps it too.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "field/dynamics.h"

namespace ipas::estimation {

// Communication graphs.

// Undirected simple graph on nodes 0..size()-1; neighbour lists are sorted ascending, no
// self-loops, no duplicates.
class CommGraph {
 public:
  // n >= 0 nodes and no edges. Throws std::invalid_argument for n < 0.
  explicit CommGraph(int n = 0);

  static CommGraph Complete(int n);
  // i ~ i+1 (mod n). n = 2: one edge; n <= 1: no edges.
  static CommGraph Ring(int n);
  // Range-limited disk graph: i ~ j iff ||p_i - p_j||_2 <= radius (same units as the positions;
  // radius < 0 gives no edges).
  static CommGraph Disk(const std::vector<Eigen::Vector2d>& positions, double radius);

  // Adds the undirected edge {i, j}; a repeated edge is ignored. Throws std::invalid_argument for
  // i == j or an index outside [0, size()).
  void AddEdge(int i, int j);

  int size() const { return static_cast<int>(adjacency_.size()); }
  const std::vector<int>& Neighbours(int i) const { return adjacency_.at(i); }
  int Degree(int i) const { return static_cast<int>(adjacency_.at(i).size()); }
  bool HasEdge(int i, int j) const;
  int NumEdges() const;

  // True for 0 or 1 nodes, else iff every node reaches every other.
  bool IsConnected() const;
  // Component label of each node: the smallest node id in its connected component.
  std::vector<int> Components() const;
  // Number of nodes in each node's connected component (1 for an isolated node). This is the N
  // the ICF divides the prior by (see IcfNode::BeginUpdate).
  std::vector<int> ComponentSizes() const;

 private:
  std::vector<std::vector<int>> adjacency_;
};

// Average-consensus weights. One round maps X_i <- X_i + sum_{j in N_i} w_ij (X_j - X_i), i.e.
// X <- W X with W_ii = self = 1 - sum_j w_ij. With W symmetric, doubly stochastic and W_ii > 0
// the iteration converges to the average of each connected component.

// Node i's row of W: the neighbours (sorted, as CommGraph::Neighbours(i)) and their weights.
struct NodeWeights {
  double self = 1.0;
  std::vector<int> neighbours;
  std::vector<double> weights;
};

struct ConsensusWeights {
  std::vector<NodeWeights> rows;

  int size() const { return static_cast<int>(rows.size()); }
  const NodeWeights& row(int i) const { return rows.at(i); }
  // The dense matrix W (for tests and analysis).
  Eigen::MatrixXd Dense() const;
};

// Metropolis-Hastings weights (Xiao, Boyd and Lall, IPSN 2005):
//   w_ij = 1 / (1 + max(d_i, d_j)) for j in N_i,  w_ii = 1 - sum_{j in N_i} w_ij.
// Chosen as the default because W is symmetric and doubly stochastic on any undirected graph with
// w_ii >= 1/(1 + d_i) > 0 (so no step size to tune, no periodic oscillation), and node i needs
// only its own and its neighbours' degrees. On the complete graph every entry is 1/n: one round
// gives the exact average.
ConsensusWeights MetropolisWeights(const CommGraph& graph);

// Kamal et al.'s Algorithm 1 form with consensus rate epsilon: w_ij = epsilon, w_ii = 1 - epsilon
// d_i. Throws std::invalid_argument unless 0 < epsilon < 1 / max_i d_i (then W is doubly
// stochastic with w_ii > 0; any epsilon > 0 is accepted for a graph without edges).
ConsensusWeights LaplacianWeights(const CommGraph& graph, double epsilon);

// Models and measurements.

// Theta_{k+1} = A Theta_k + w, w ~ N(0, Q).
struct LinearModel {
  Eigen::MatrixXd a;
  Eigen::MatrixXd q;

  // The static estimator of chapter 2: A = I, Q = 0 (prediction is then skipped exactly).
  static LinearModel Static(int n_p);
  // The time-varying model of Sec. 5.3: (5.14) A, (5.15) Q.
  static LinearModel FromDynamics(const field::DiscreteDynamics& dynamics);

  int n_p() const { return static_cast<int>(a.rows()); }
  // A == I and Q == 0 exactly.
  bool IsStatic() const;
};

// One node's measurements of one filter step: rows of h are Phi(x_s)^T (m x n_p, m may be 0),
// y = z - B, i.i.d. noise std sigma > 0 (R = sigma^2 I).
struct LocalMeasurement {
  Eigen::MatrixXd h;
  Eigen::VectorXd y;
  double sigma = 1.0;
};

// An information pair: matrix (n_p x n_p, exactly symmetric) and vector (n_p).
struct Information {
  Eigen::MatrixXd matrix;
  Eigen::VectorXd vector;
};

// U_i = H_i^T R^-1 H_i, u_i = H_i^T R^-1 y_i, R = sigma^2 I. An empty h (0 rows, or 0 x 0) gives
// zeros. Throws std::invalid_argument for mismatched sizes or sigma <= 0.
Information MeasurementInformation(const LocalMeasurement& m, int n_p);

// Centralized reference and local filters (information form).

// The information-form Kalman filter. With all nodes' measurements it is the centralized
// reference; with one node's own measurements it is that node's `local` filter.
//   update: J^+ = J^- + sum_i U_i,  J^+ Theta^+ = J^- Theta^- + sum_i u_i
//   (5.3)-(5.4) predict: Theta^- = A Theta^+,  P^- = A P^+ A^T + Q,  J^- = (P^-)^-1
// Equals KalmanFilter with KalmanUpdate::kFullRow (kalman.h) in exact arithmetic.
class InformationFilter {
 public:
  // Preconditions: model A, Q square of one size n_p >= 1; lambda_0 > 0 (throws otherwise).
  InformationFilter(const LinearModel& model, double lambda_0);

  void Predict();
  // Sums the measurements' information in the given order (the caller's canonical order, e.g.
  // by node id); empty measurements contribute nothing.
  void Update(const std::vector<LocalMeasurement>& measurements);

  const Eigen::VectorXd& mean() const { return theta_; }
  const Eigen::MatrixXd& covariance() const { return p_; }
  const Eigen::MatrixXd& information() const { return j_; }

 private:
  LinearModel model_;
  Eigen::VectorXd theta_;
  Eigen::MatrixXd p_, j_;
};

// `local` mode: node `id` filters its own measurements only, and sends nothing.
class LocalNode {
 public:
  LocalNode(int id, const LinearModel& model, double lambda_0)
      : id_(id), filter_(model, lambda_0) {}

  int id() const { return id_; }
  void Predict() { filter_.Predict(); }
  void Update(const LocalMeasurement& m) { filter_.Update({m}); }
  const Eigen::VectorXd& mean() const { return filter_.mean(); }
  const Eigen::MatrixXd& covariance() const { return filter_.covariance(); }

 private:
  int id_;
  InformationFilter filter_;
};

// Information-weighted consensus filter: Kamal, Farrell and Roy-Chowdhury, "Information weighted
// consensus filters and their application in distributed camera networks", IEEE TAC 58(12),
// 2013, Algorithm 1, with node i holding prior (x_i^-, J_i^-) and N nodes in its component:
//   BeginUpdate   V_i^0 = J_i^- / N + U_i,   v_i^0 = J_i^- x_i^- / N + u_i
//   round k       V_i^k = V_i^{k-1} + sum_{j in N_i, ascending} w_ij (V_j^{k-1} - V_i^{k-1}),
//                 v_i^k likewise, with the same weights
//   FinishUpdate  x_i^+ = (V_i^L)^-1 v_i^L,   J_i^+ = N V_i^L,   P_i^+ = (J_i^+)^-1
//   Predict       x_i^- = A x_i^+,   J_i^- = (A (J_i^+)^-1 A^T + Q)^-1
// The paper uses W = I - epsilon Laplacian (LaplacianWeights); any symmetric doubly stochastic W
// is admissible and MetropolisWeights is the default. With identical priors and L -> infinity
// every node reaches the centralized estimate and covariance.

// The message of one consensus round: node `from`'s (V^k, v^k) before round k+1, k = `round`.
struct IcfMessage {
  int from = -1;
  int step = 0;   // index of the node's update (0 for the first BeginUpdate)
  int round = 0;  // k: 0 carries (V^0, v^0)
  Eigen::MatrixXd matrix;  // V_i^k, exactly symmetric
  Eigen::VectorXd vector;  // v_i^k
};

class IcfNode {
 public:
  // Preconditions as InformationFilter; id >= 0.
  IcfNode(int id, const LinearModel& model, double lambda_0);

  int id() const { return id_; }
  // Only between updates (throws std::logic_error inside one).
  void Predict();
  // Starts update `step()` with this node's measurement. network_size >= 1 is the number of nodes
  // in this node's connected component of this step's graph (CommGraph::ComponentSizes); an
  // isolated node (network_size 1, no rounds) therefore does exactly its local update. Throws
  // std::logic_error inside an update, std::invalid_argument for a bad measurement or size.
  void BeginUpdate(const LocalMeasurement& m, int network_size);
  // The outgoing message of the current round (throws std::logic_error outside an update).
  IcfMessage Message() const;
  // One round from the neighbours' messages of the current round, in any order: they are sorted
  // by sender. Throws std::invalid_argument unless the senders are exactly weights.neighbours and
  // every message has this node's step, round and dimension.
  void ConsensusRound(const NodeWeights& weights, std::vector<IcfMessage> received);
  // Ends the update: posterior from (V^L, v^L). Throws std::logic_error outside an update.
  void FinishUpdate();

  bool in_update() const { return in_update_; }
  int step() const { return step_; }
  int round() const { return round_; }
  const Eigen::VectorXd& mean() const { return theta_; }
  const Eigen::MatrixXd& covariance() const { return p_; }
  const Eigen::MatrixXd& information() const { return j_; }
  // A rejoining node (state transfer): the posterior (x_i^+, J_i^+ = (P_i^+)^-1) of update
  // `step` - 1, so that the next update is `step`. Only between updates (throws
  // std::logic_error inside one, std::invalid_argument for wrong sizes or step < 0).
  void Restore(int step, const Eigen::VectorXd& mean, const Eigen::MatrixXd& covariance);

 private:
  int id_;
  LinearModel model_;
  Eigen::VectorXd theta_;
  Eigen::MatrixXd p_, j_;
  bool in_update_ = false;
  int step_ = 0, round_ = 0, network_size_ = 1;
  Eigen::MatrixXd v_mat_;
  Eigen::VectorXd v_vec_;
};

// The in-process engine for one consensus phase: `rounds` synchronous rounds in which every node
// publishes Message() and then ConsensusRound()s on its graph neighbours' messages. nodes[i] must
// have id i and be inside an update; weights must be built on `graph`. Throws
// std::invalid_argument for mismatched sizes.
void RunConsensusRounds(const CommGraph& graph, const ConsensusWeights& weights,
                        std::vector<IcfNode>& nodes, int rounds);

// One ICF update of every node: BeginUpdate(measurements[i], component size), `rounds` rounds,
// FinishUpdate. Prediction stays with the caller.
void RunIcfUpdate(const CommGraph& graph, const ConsensusWeights& weights,
                  std::vector<IcfNode>& nodes, const std::vector<LocalMeasurement>& measurements,
                  int rounds);

// Kalman-consensus filter: Olfati-Saber, "Kalman-consensus filter: optimality, stability, and
// performance", IEEE CDC 2009, Algorithm 1. Node i with prior (xbar_i, P_i) broadcasts
// m_i = (u_i, U_i, xbar_i) once per step and, with N_i+ = N_i u {i} taken in ascending id,
//   y_i = sum_{j in N_i+} u_j,   S_i = sum_{j in N_i+} U_j,   M_i = (P_i^-1 + S_i)^-1
//   xhat_i = xbar_i + M_i (y_i - S_i xbar_i)
//            + gamma_i M_i sum_{j in N_i, ascending} (xbar_j - xbar_i)
//   gamma_i = epsilon / (1 + ||M_i||_F)      (consensus gain C_i = gamma_i M_i)
//   Predict: P_i = A M_i A^T + Q,   xbar_i = A xhat_i
// epsilon >= 0 is the consensus gain parameter (the paper's epsilon; 0 turns the consensus term
// off, leaving neighbourhood fusion only). On the complete graph with identical priors, S_i and
// y_i are the centralized sums and the consensus term vanishes: KCF equals the centralized filter.

struct KcfMessage {
  int from = -1;
  int step = 0;
  Eigen::VectorXd prior_mean;   // xbar_i
  Eigen::VectorXd info_vector;  // u_i
  Eigen::MatrixXd info_matrix;  // U_i, exactly symmetric
};

class KcfNode {
 public:
  // Preconditions as InformationFilter; id >= 0; epsilon >= 0 (throws otherwise).
  KcfNode(int id, const LinearModel& model, double lambda_0, double epsilon);

  int id() const { return id_; }
  double epsilon() const { return epsilon_; }
  // Only between updates (throws std::logic_error inside one).
  void Predict();
  // Starts update `step()`: computes (u_i, U_i) and returns the message to broadcast.
  KcfMessage BeginUpdate(const LocalMeasurement& m);
  // The message of the current update (throws std::logic_error outside an update).
  const KcfMessage& Message() const;
  // Ends the update from the neighbours' messages, in any order (sorted by sender). Throws
  // std::invalid_argument unless the senders are exactly `neighbours` (sorted, this step's graph)
  // with this node's step and dimension.
  void FinishUpdate(const std::vector<int>& neighbours, std::vector<KcfMessage> received);

  bool in_update() const { return in_update_; }
  int step() const { return step_; }
  const Eigen::VectorXd& mean() const { return theta_; }
  const Eigen::MatrixXd& covariance() const { return p_; }
  // gamma_i of the last update (0 before the first).
  double last_gamma() const { return last_gamma_; }
  // A rejoining node (state transfer): the posterior (xhat_i, M_i) of update `step` - 1. As
  // IcfNode::Restore.
  void Restore(int step, const Eigen::VectorXd& mean, const Eigen::MatrixXd& covariance);

 private:
  int id_;
  LinearModel model_;
  double epsilon_;
  Eigen::VectorXd theta_;
  Eigen::MatrixXd p_;
  bool in_update_ = false;
  int step_ = 0;
  double last_gamma_ = 0.0;
  KcfMessage message_;
};

// One KCF update of every node (nodes[i] with id i): BeginUpdate, exchange with graph
// neighbours, FinishUpdate. Prediction stays with the caller.
void RunKcfUpdate(const CommGraph& graph, std::vector<KcfNode>& nodes,
                  const std::vector<LocalMeasurement>& measurements);

// State transfer to a rejoining node (docs/ALGORITHMS.md, Restarts by state transfer): a
// node's posterior at the end of a step, as its neighbours hand it over.
struct NodeEstimate {
  int from = -1;
  Eigen::VectorXd mean;
  Eigen::MatrixXd covariance;  // exactly symmetric
};

// The rejoining node's prior from its neighbours' estimates, combined in ascending `from`
// (exactly symmetric covariance). Throws std::invalid_argument for none, mismatched sizes or a
// sender twice.
//   ICF, the average of the information pairs (covariance intersection with equal weights):
//     J = (1/n) sum_j P_j^-1,   J x = (1/n) sum_j P_j^-1 x_j,   P = J^-1
//   KCF, the average of the estimates and of the covariances:
//     x = (1/n) sum_j x_j,   P = (1/n) sum_j P_j
NodeEstimate CombineIcfEstimates(std::vector<NodeEstimate> estimates);
NodeEstimate CombineKcfEstimates(std::vector<NodeEstimate> estimates);

// Message sizes, for bytes-per-node accounting. A payload is a fixed header (sender, step, round,
// n_p as 32-bit integers) plus 8 bytes per double; symmetric matrices count their upper triangle
// n_p (n_p + 1) / 2, since every matrix a node sends is exactly symmetric (PackUpper/UnpackUpper
// are lossless). Transport overhead (RTPS headers, discovery) is not included.
inline constexpr std::size_t kMessageHeaderBytes = 16;
// (V, v): n_p (n_p + 1) / 2 + n_p doubles. An ICF node sends one per round.
std::size_t IcfMessageBytes(int n_p);
// (xbar, u, U): n_p (n_p + 1) / 2 + 2 n_p doubles. A KCF node sends one per step.
std::size_t KcfMessageBytes(int n_p);

// Row-major upper triangle of a square matrix, and back (mirrored into the lower triangle).
std::vector<double> PackUpper(const Eigen::MatrixXd& m);
Eigen::MatrixXd UnpackUpper(const std::vector<double>& packed, int n);

}  // namespace ipas::estimation
