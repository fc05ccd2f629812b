#include "estimation/consensus.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <string>

namespace ipas::estimation {
namespace {

// Exactly symmetric: entries (a, b) and (b, a) are the same sum of the same two doubles.
Eigen::MatrixXd Symmetrised(const Eigen::MatrixXd& m) { return 0.5 * (m + m.transpose()); }

Eigen::MatrixXd SpdInverse(const Eigen::MatrixXd& m) {
  return Symmetrised(m.ldlt().solve(Eigen::MatrixXd::Identity(m.rows(), m.cols())));
}

std::string IdList(const std::vector<int>& ids) {
  std::ostringstream s;
  s << "{";
  for (std::size_t k = 0; k < ids.size(); ++k) s << (k ? ", " : "") << ids[k];
  s << "}";
  return s.str();
}

void ValidateModel(const LinearModel& model, double lambda_0) {
  const auto n = model.a.rows();
  if (n < 1 || model.a.cols() != n || model.q.rows() != n || model.q.cols() != n) {
    std::ostringstream s;
    s << "consensus filter: model A is " << model.a.rows() << "x" << model.a.cols() << " and Q is "
      << model.q.rows() << "x" << model.q.cols() << "; both must be n_p x n_p with n_p >= 1";
    throw std::invalid_argument(s.str());
  }
  if (!(lambda_0 > 0.0) || !std::isfinite(lambda_0))
    throw std::invalid_argument("consensus filter: lambda_0 = " + std::to_string(lambda_0) +
                                " must be finite and > 0");
}

// (5.3)-(5.4) in covariance form, then the information matrix; the static model is skipped so
// that its information accumulates exactly.
void PredictState(const LinearModel& model, Eigen::VectorXd& theta, Eigen::MatrixXd& p,
                  Eigen::MatrixXd* j) {
  if (model.IsStatic()) return;
  theta = model.a * theta;
  p = Symmetrised(model.a * p * model.a.transpose() + model.q);
  if (j != nullptr) *j = SpdInverse(p);
}

template <typename Message>
void SortAndCheckSenders(std::vector<Message>& received, const std::vector<int>& expected,
                         int self, const char* what) {
  std::sort(received.begin(), received.end(),
            [](const Message& x, const Message& y) { return x.from < y.from; });
  std::vector<int> got;
  got.reserve(received.size());
  for (const Message& m : received) got.push_back(m.from);
  if (got != expected) {
    throw std::invalid_argument(std::string(what) + ": node " + std::to_string(self) +
                                " expected messages from " + IdList(expected) + ", got " +
                                IdList(got));
  }
}

void CheckRestore(const char* who, int id, bool in_update, int n, int step,
                  const Eigen::VectorXd& mean, const Eigen::MatrixXd& covariance) {
  if (in_update)
    throw std::logic_error(std::string(who) + " " + std::to_string(id) + ": Restore inside an update");
  if (step < 0 || mean.size() != n || covariance.rows() != n || covariance.cols() != n)
    throw std::invalid_argument(std::string(who) + " " + std::to_string(id) + ": Restore of step " +
                                std::to_string(step) + " with sizes " +
                                std::to_string(mean.size()) + ", " +
                                std::to_string(covariance.rows()) + "x" +
                                std::to_string(covariance.cols()) + " (n_p " + std::to_string(n) +
                                ")");
}

}  // namespace

CommGraph::CommGraph(int n) {
  if (n < 0) throw std::invalid_argument("CommGraph: n = " + std::to_string(n) + " < 0");
  adjacency_.resize(n);
}

CommGraph CommGraph::Complete(int n) {
  CommGraph g(n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) g.AddEdge(i, j);
  return g;
}

CommGraph CommGraph::Ring(int n) {
  CommGraph g(n);
  for (int i = 0; i + 1 < n; ++i) g.AddEdge(i, i + 1);
  if (n >= 3) g.AddEdge(n - 1, 0);
  return g;
}

CommGraph CommGraph::Disk(const std::vector<Eigen::Vector2d>& positions, double radius) {
  const int n = static_cast<int>(positions.size());
  CommGraph g(n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if ((positions[i] - positions[j]).norm() <= radius) g.AddEdge(i, j);
  return g;
}

void CommGraph::AddEdge(int i, int j) {
  if (i == j || i < 0 || j < 0 || i >= size() || j >= size()) {
    throw std::invalid_argument("CommGraph::AddEdge(" + std::to_string(i) + ", " +
                                std::to_string(j) + ") on " + std::to_string(size()) +
                                " nodes: need two distinct nodes in range");
  }
  auto insert = [](std::vector<int>& list, int v) {
    const auto it = std::lower_bound(list.begin(), list.end(), v);
    if (it == list.end() || *it != v) list.insert(it, v);
  };
  insert(adjacency_[i], j);
  insert(adjacency_[j], i);
}

bool CommGraph::HasEdge(int i, int j) const {
  if (i < 0 || i >= size()) return false;
  return std::binary_search(adjacency_[i].begin(), adjacency_[i].end(), j);
}

int CommGraph::NumEdges() const {
  int twice = 0;
  for (const auto& list : adjacency_) twice += static_cast<int>(list.size());
  return twice / 2;
}

std::vector<int> CommGraph::Components() const {
  std::vector<int> label(size(), -1);
  for (int root = 0; root < size(); ++root) {
    if (label[root] >= 0) continue;
    // Roots are visited in ascending order, so each label is its component's smallest id.
    std::queue<int> open;
    open.push(root);
    label[root] = root;
    while (!open.empty()) {
      const int u = open.front();
      open.pop();
      for (int v : adjacency_[u]) {
        if (label[v] >= 0) continue;
        label[v] = root;
        open.push(v);
      }
    }
  }
  return label;
}

std::vector<int> CommGraph::ComponentSizes() const {
  const std::vector<int> label = Components();
  std::vector<int> count(size(), 0), sizes(size());
  for (int l : label) ++count[l];
  for (int i = 0; i < size(); ++i) sizes[i] = count[label[i]];
  return sizes;
}

bool CommGraph::IsConnected() const {
  const std::vector<int> label = Components();
  return std::all_of(label.begin(), label.end(), [](int l) { return l == 0; });
}

Eigen::MatrixXd ConsensusWeights::Dense() const {
  const int n = size();
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    w(i, i) = rows[i].self;
    for (std::size_t k = 0; k < rows[i].neighbours.size(); ++k)
      w(i, rows[i].neighbours[k]) = rows[i].weights[k];
  }
  return w;
}

ConsensusWeights MetropolisWeights(const CommGraph& graph) {
  ConsensusWeights w;
  w.rows.resize(graph.size());
  for (int i = 0; i < graph.size(); ++i) {
    NodeWeights& row = w.rows[i];
    row.neighbours = graph.Neighbours(i);
    double sum = 0.0;
    for (int j : row.neighbours) {
      const double wij = 1.0 / (1.0 + std::max(graph.Degree(i), graph.Degree(j)));
      row.weights.push_back(wij);
      sum += wij;
    }
    row.self = 1.0 - sum;
  }
  return w;
}

ConsensusWeights LaplacianWeights(const CommGraph& graph, double epsilon) {
  int max_degree = 0;
  for (int i = 0; i < graph.size(); ++i) max_degree = std::max(max_degree, graph.Degree(i));
  if (!(epsilon > 0.0) || epsilon * max_degree >= 1.0) {
    throw std::invalid_argument("LaplacianWeights: epsilon = " + std::to_string(epsilon) +
                                " must lie in (0, 1/max degree), max degree " +
                                std::to_string(max_degree));
  }
  ConsensusWeights w;
  w.rows.resize(graph.size());
  for (int i = 0; i < graph.size(); ++i) {
    NodeWeights& row = w.rows[i];
    row.neighbours = graph.Neighbours(i);
    row.weights.assign(row.neighbours.size(), epsilon);
    row.self = 1.0 - epsilon * graph.Degree(i);
  }
  return w;
}

LinearModel LinearModel::Static(int n_p) {
  return {Eigen::MatrixXd::Identity(n_p, n_p), Eigen::MatrixXd::Zero(n_p, n_p)};
}

LinearModel LinearModel::FromDynamics(const field::DiscreteDynamics& dynamics) {
  return {dynamics.a, dynamics.q};
}

bool LinearModel::IsStatic() const {
  return a.rows() == a.cols() && a == Eigen::MatrixXd::Identity(a.rows(), a.cols()) &&
         (q.array() == 0.0).all();
}

Information MeasurementInformation(const LocalMeasurement& m, int n_p) {
  Information info{Eigen::MatrixXd::Zero(n_p, n_p), Eigen::VectorXd::Zero(n_p)};
  if (m.h.rows() == 0 && m.y.size() == 0) return info;
  if (m.h.cols() != n_p || m.y.size() != m.h.rows() || !(m.sigma > 0.0) ||
      !std::isfinite(m.sigma)) {
    std::ostringstream s;
    s << "MeasurementInformation: h is " << m.h.rows() << "x" << m.h.cols() << ", y has "
      << m.y.size() << " entries, sigma = " << m.sigma << "; need h m x " << n_p
      << ", y of size m, sigma finite and > 0";
    throw std::invalid_argument(s.str());
  }
  const double r_inv = 1.0 / (m.sigma * m.sigma);
  info.matrix = Symmetrised(r_inv * (m.h.transpose() * m.h));  // U_i = H_i^T R^-1 H_i
  info.vector = r_inv * (m.h.transpose() * m.y);               // u_i = H_i^T R^-1 y_i
  return info;
}

InformationFilter::InformationFilter(const LinearModel& model, double lambda_0) : model_(model) {
  ValidateModel(model, lambda_0);
  const int n = model.n_p();
  theta_ = Eigen::VectorXd::Zero(n);
  p_ = lambda_0 * Eigen::MatrixXd::Identity(n, n);
  j_ = (1.0 / lambda_0) * Eigen::MatrixXd::Identity(n, n);
}

void InformationFilter::Predict() { PredictState(model_, theta_, p_, &j_); }

void InformationFilter::Update(const std::vector<LocalMeasurement>& measurements) {
  const int n = model_.n_p();
  Eigen::MatrixXd j = j_;
  Eigen::VectorXd b = j_ * theta_;
  for (const LocalMeasurement& m : measurements) {
    const Information info = MeasurementInformation(m, n);
    j += info.matrix;
    b += info.vector;
  }
  theta_ = j.ldlt().solve(b);
  j_ = j;
  p_ = SpdInverse(j_);
}

IcfNode::IcfNode(int id, const LinearModel& model, double lambda_0) : id_(id), model_(model) {
  ValidateModel(model, lambda_0);
  if (id < 0) throw std::invalid_argument("IcfNode: id = " + std::to_string(id) + " < 0");
  const int n = model.n_p();
  theta_ = Eigen::VectorXd::Zero(n);
  p_ = lambda_0 * Eigen::MatrixXd::Identity(n, n);
  j_ = (1.0 / lambda_0) * Eigen::MatrixXd::Identity(n, n);
}

void IcfNode::Predict() {
  if (in_update_)
    throw std::logic_error("IcfNode " + std::to_string(id_) + ": Predict inside update " +
                           std::to_string(step_));
  PredictState(model_, theta_, p_, &j_);
}

void IcfNode::BeginUpdate(const LocalMeasurement& m, int network_size) {
  if (in_update_)
    throw std::logic_error("IcfNode " + std::to_string(id_) + ": BeginUpdate inside update " +
                           std::to_string(step_));
  if (network_size < 1)
    throw std::invalid_argument("IcfNode " + std::to_string(id_) + ": network_size = " +
                                std::to_string(network_size) + " < 1");
  const Information info = MeasurementInformation(m, model_.n_p());
  const double n = static_cast<double>(network_size);
  v_mat_ = j_ / n + info.matrix;             // V_i^0 = J_i^- / N + U_i
  v_vec_ = (j_ * theta_) / n + info.vector;  // v_i^0 = J_i^- x_i^- / N + u_i
  network_size_ = network_size;
  round_ = 0;
  in_update_ = true;
}

IcfMessage IcfNode::Message() const {
  if (!in_update_)
    throw std::logic_error("IcfNode " + std::to_string(id_) + ": Message outside an update");
  return {id_, step_, round_, v_mat_, v_vec_};
}

void IcfNode::ConsensusRound(const NodeWeights& weights, std::vector<IcfMessage> received) {
  if (!in_update_)
    throw std::logic_error("IcfNode " + std::to_string(id_) + ": ConsensusRound outside an update");
  if (weights.weights.size() != weights.neighbours.size())
    throw std::invalid_argument("IcfNode " + std::to_string(id_) + ": " +
                                std::to_string(weights.weights.size()) + " weights for " +
                                std::to_string(weights.neighbours.size()) + " neighbours");
  SortAndCheckSenders(received, weights.neighbours, id_, "IcfNode::ConsensusRound");
  const int n = model_.n_p();
  for (const IcfMessage& m : received) {
    if (m.step != step_ || m.round != round_ || m.matrix.rows() != n || m.matrix.cols() != n ||
        m.vector.size() != n) {
      std::ostringstream s;
      s << "IcfNode " << id_ << " at step " << step_ << " round " << round_ << ": message from "
        << m.from << " has step " << m.step << " round " << m.round << " and sizes "
        << m.matrix.rows() << "x" << m.matrix.cols() << ", " << m.vector.size() << " (n_p " << n
        << ")";
      throw std::invalid_argument(s.str());
    }
  }
  // V_i^k = V_i^{k-1} + sum_j w_ij (V_j^{k-1} - V_i^{k-1}), neighbours ascending. The difference
  // form keeps an agreed value exactly fixed and, entry by entry, keeps V exactly symmetric.
  Eigen::MatrixXd next_mat = v_mat_;
  Eigen::VectorXd next_vec = v_vec_;
  for (std::size_t k = 0; k < received.size(); ++k) {
    const double w = weights.weights[k];
    next_mat += w * (received[k].matrix - v_mat_);
    next_vec += w * (received[k].vector - v_vec_);
  }
  v_mat_ = std::move(next_mat);
  v_vec_ = std::move(next_vec);
  ++round_;
}

void IcfNode::FinishUpdate() {
  if (!in_update_)
    throw std::logic_error("IcfNode " + std::to_string(id_) + ": FinishUpdate outside an update");
  theta_ = v_mat_.ldlt().solve(v_vec_);                   // x_i^+ = (V_i^L)^-1 v_i^L
  j_ = static_cast<double>(network_size_) * v_mat_;       // J_i^+ = N V_i^L
  p_ = SpdInverse(j_);
  in_update_ = false;
  ++step_;
}

void IcfNode::Restore(int step, const Eigen::VectorXd& mean, const Eigen::MatrixXd& covariance) {
  CheckRestore("IcfNode", id_, in_update_, model_.n_p(), step, mean, covariance);
  theta_ = mean;
  p_ = covariance;
  j_ = SpdInverse(covariance);
  step_ = step;
  round_ = 0;
}

namespace {

// Sorted by sender, checked: at least one, one size, no sender twice.
int SortEstimates(std::vector<NodeEstimate>& e, const char* what) {
  std::sort(e.begin(), e.end(),
            [](const NodeEstimate& a, const NodeEstimate& b) { return a.from < b.from; });
  if (e.empty()) throw std::invalid_argument(std::string(what) + ": no estimates");
  const auto n = e.front().mean.size();
  for (std::size_t k = 0; k < e.size(); ++k) {
    if (e[k].mean.size() != n || e[k].covariance.rows() != n || e[k].covariance.cols() != n ||
        (k > 0 && e[k].from == e[k - 1].from))
      throw std::invalid_argument(std::string(what) + ": estimate from " +
                                  std::to_string(e[k].from) + " is a repeat or has sizes " +
                                  std::to_string(e[k].mean.size()) + ", " +
                                  std::to_string(e[k].covariance.rows()) + "x" +
                                  std::to_string(e[k].covariance.cols()) + " (n_p " +
                                  std::to_string(n) + ")");
  }
  return static_cast<int>(n);
}

}  // namespace

NodeEstimate CombineIcfEstimates(std::vector<NodeEstimate> estimates) {
  const int n = SortEstimates(estimates, "CombineIcfEstimates");
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd jx = Eigen::VectorXd::Zero(n);
  for (const NodeEstimate& e : estimates) {
    const Eigen::MatrixXd j_e = SpdInverse(e.covariance);
    j += j_e;
    jx += j_e * e.mean;
  }
  const double count = static_cast<double>(estimates.size());
  j /= count;  // J = (1/n) sum_j P_j^-1
  jx /= count;
  NodeEstimate out;
  out.mean = j.ldlt().solve(jx);
  out.covariance = SpdInverse(j);
  return out;
}

NodeEstimate CombineKcfEstimates(std::vector<NodeEstimate> estimates) {
  const int n = SortEstimates(estimates, "CombineKcfEstimates");
  NodeEstimate out;
  out.mean = Eigen::VectorXd::Zero(n);
  out.covariance = Eigen::MatrixXd::Zero(n, n);
  for (const NodeEstimate& e : estimates) {
    out.mean += e.mean;
    out.covariance += e.covariance;
  }
  const double count = static_cast<double>(estimates.size());
  out.mean /= count;
  out.covariance = Symmetrised(out.covariance / count);
  return out;
}

void RunConsensusRounds(const CommGraph& graph, const ConsensusWeights& weights,
                        std::vector<IcfNode>& nodes, int rounds) {
  const int n = graph.size();
  if (weights.size() != n || static_cast<int>(nodes.size()) != n || rounds < 0) {
    throw std::invalid_argument("RunConsensusRounds: graph has " + std::to_string(n) +
                                " nodes, weights " + std::to_string(weights.size()) + ", nodes " +
                                std::to_string(nodes.size()) + ", rounds " +
                                std::to_string(rounds));
  }
  for (int i = 0; i < n; ++i)
    if (nodes[i].id() != i)
      throw std::invalid_argument("RunConsensusRounds: nodes[" + std::to_string(i) + "] has id " +
                                  std::to_string(nodes[i].id()));
  std::vector<IcfMessage> published(n);
  for (int k = 0; k < rounds; ++k) {
    for (int i = 0; i < n; ++i) published[i] = nodes[i].Message();
    for (int i = 0; i < n; ++i) {
      std::vector<IcfMessage> received;
      received.reserve(graph.Neighbours(i).size());
      for (int j : graph.Neighbours(i)) received.push_back(published[j]);
      nodes[i].ConsensusRound(weights.row(i), std::move(received));
    }
  }
}

void RunIcfUpdate(const CommGraph& graph, const ConsensusWeights& weights,
                  std::vector<IcfNode>& nodes, const std::vector<LocalMeasurement>& measurements,
                  int rounds) {
  if (measurements.size() != nodes.size() || static_cast<int>(nodes.size()) != graph.size()) {
    throw std::invalid_argument("RunIcfUpdate: " + std::to_string(measurements.size()) +
                                " measurements for " + std::to_string(nodes.size()) +
                                " nodes on a graph of " + std::to_string(graph.size()));
  }
  const std::vector<int> sizes = graph.ComponentSizes();
  for (std::size_t i = 0; i < nodes.size(); ++i) nodes[i].BeginUpdate(measurements[i], sizes[i]);
  RunConsensusRounds(graph, weights, nodes, rounds);
  for (IcfNode& node : nodes) node.FinishUpdate();
}

KcfNode::KcfNode(int id, const LinearModel& model, double lambda_0, double epsilon)
    : id_(id), model_(model), epsilon_(epsilon) {
  ValidateModel(model, lambda_0);
  if (id < 0) throw std::invalid_argument("KcfNode: id = " + std::to_string(id) + " < 0");
  if (!(epsilon >= 0.0) || !std::isfinite(epsilon))
    throw std::invalid_argument("KcfNode: epsilon = " + std::to_string(epsilon) +
                                " must be finite and >= 0");
  const int n = model.n_p();
  theta_ = Eigen::VectorXd::Zero(n);
  p_ = lambda_0 * Eigen::MatrixXd::Identity(n, n);
}

void KcfNode::Predict() {
  if (in_update_)
    throw std::logic_error("KcfNode " + std::to_string(id_) + ": Predict inside update " +
                           std::to_string(step_));
  PredictState(model_, theta_, p_, nullptr);  // P_i = A M_i A^T + Q, xbar_i = A xhat_i
}

void KcfNode::Restore(int step, const Eigen::VectorXd& mean, const Eigen::MatrixXd& covariance) {
  CheckRestore("KcfNode", id_, in_update_, model_.n_p(), step, mean, covariance);
  theta_ = mean;
  p_ = covariance;
  step_ = step;
}

KcfMessage KcfNode::BeginUpdate(const LocalMeasurement& m) {
  if (in_update_)
    throw std::logic_error("KcfNode " + std::to_string(id_) + ": BeginUpdate inside update " +
                           std::to_string(step_));
  Information info = MeasurementInformation(m, model_.n_p());
  message_ = {id_, step_, theta_, std::move(info.vector), std::move(info.matrix)};
  in_update_ = true;
  return message_;
}

const KcfMessage& KcfNode::Message() const {
  if (!in_update_)
    throw std::logic_error("KcfNode " + std::to_string(id_) + ": Message outside an update");
  return message_;
}

void KcfNode::FinishUpdate(const std::vector<int>& neighbours, std::vector<KcfMessage> received) {
  if (!in_update_)
    throw std::logic_error("KcfNode " + std::to_string(id_) + ": FinishUpdate outside an update");
  SortAndCheckSenders(received, neighbours, id_, "KcfNode::FinishUpdate");
  const int n = model_.n_p();
  for (const KcfMessage& m : received) {
    if (m.step != step_ || m.prior_mean.size() != n || m.info_vector.size() != n ||
        m.info_matrix.rows() != n || m.info_matrix.cols() != n) {
      std::ostringstream s;
      s << "KcfNode " << id_ << " at step " << step_ << ": message from " << m.from
        << " has step " << m.step << " and sizes " << m.prior_mean.size() << ", "
        << m.info_vector.size() << ", " << m.info_matrix.rows() << "x" << m.info_matrix.cols()
        << " (n_p " << n << ")";
      throw std::invalid_argument(s.str());
    }
  }
  // y_i, S_i over N_i+ = N_i u {i} in ascending id, the node's own message in its place.
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
  bool own_added = false;
  auto add = [&](const KcfMessage& m) {
    s += m.info_matrix;
    y += m.info_vector;
  };
  for (const KcfMessage& m : received) {
    if (!own_added && id_ < m.from) {
      add(message_);
      own_added = true;
    }
    add(m);
  }
  if (!own_added) add(message_);
  const Eigen::VectorXd& xbar = message_.prior_mean;
  Eigen::VectorXd disagreement = Eigen::VectorXd::Zero(n);
  for (const KcfMessage& m : received) disagreement += m.prior_mean - xbar;
  const Eigen::MatrixXd m_i = SpdInverse(SpdInverse(p_) + s);  // M_i = (P_i^-1 + S_i)^-1
  const double gamma = epsilon_ / (1.0 + m_i.norm());        // ||M_i||_F
  theta_ = xbar + m_i * (y - s * xbar) + gamma * (m_i * disagreement);
  p_ = m_i;
  last_gamma_ = gamma;
  in_update_ = false;
  ++step_;
}

void RunKcfUpdate(const CommGraph& graph, std::vector<KcfNode>& nodes,
                  const std::vector<LocalMeasurement>& measurements) {
  const int n = graph.size();
  if (static_cast<int>(nodes.size()) != n || static_cast<int>(measurements.size()) != n) {
    throw std::invalid_argument("RunKcfUpdate: " + std::to_string(measurements.size()) +
                                " measurements for " + std::to_string(nodes.size()) +
                                " nodes on a graph of " + std::to_string(n));
  }
  std::vector<KcfMessage> published(n);
  for (int i = 0; i < n; ++i) {
    if (nodes[i].id() != i)
      throw std::invalid_argument("RunKcfUpdate: nodes[" + std::to_string(i) + "] has id " +
                                  std::to_string(nodes[i].id()));
    published[i] = nodes[i].BeginUpdate(measurements[i]);
  }
  for (int i = 0; i < n; ++i) {
    std::vector<KcfMessage> received;
    received.reserve(graph.Neighbours(i).size());
    for (int j : graph.Neighbours(i)) received.push_back(published[j]);
    nodes[i].FinishUpdate(graph.Neighbours(i), std::move(received));
  }
}

std::size_t IcfMessageBytes(int n_p) {
  const std::size_t n = static_cast<std::size_t>(std::max(n_p, 0));
  return kMessageHeaderBytes + 8 * (n * (n + 1) / 2 + n);
}

std::size_t KcfMessageBytes(int n_p) {
  const std::size_t n = static_cast<std::size_t>(std::max(n_p, 0));
  return kMessageHeaderBytes + 8 * (n * (n + 1) / 2 + 2 * n);
}

std::vector<double> PackUpper(const Eigen::MatrixXd& m) {
  if (m.rows() != m.cols())
    throw std::invalid_argument("PackUpper: matrix is " + std::to_string(m.rows()) + "x" +
                                std::to_string(m.cols()) + ", not square");
  std::vector<double> packed;
  packed.reserve(static_cast<std::size_t>(m.rows() * (m.rows() + 1) / 2));
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = r; c < m.cols(); ++c) packed.push_back(m(r, c));
  return packed;
}

Eigen::MatrixXd UnpackUpper(const std::vector<double>& packed, int n) {
  if (n < 0 || packed.size() != static_cast<std::size_t>(n) * (n + 1) / 2)
    throw std::invalid_argument("UnpackUpper: " + std::to_string(packed.size()) +
                                " values for n = " + std::to_string(n));
  Eigen::MatrixXd m(n, n);
  std::size_t k = 0;
  for (int r = 0; r < n; ++r)
    for (int c = r; c < n; ++c) {
      m(r, c) = packed[k++];
      m(c, r) = m(r, c);
    }
  return m;
}

}  // namespace ipas::estimation
