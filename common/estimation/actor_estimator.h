// The estimate an actor plans on, whatever the estimation mode (estimation.mode): in mode
// centralized its own Kalman filter (kalman.h) fused from the sensors' reports, as the
// dissertation's actor; in modes icf | kcf | local its node of the sensor network (network.h),
// which has no measurements of its own and is updated by the engine's network step. Pure Eigen;
// no DDS.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "estimation/kalman.h"
#include "estimation/network.h"

namespace ipas::estimation {

class ActorEstimator {
 public:
  // Centralized: KalmanFilter(A, Q, lambda_0, update). Otherwise NetworkNode(node_id, network,
  // {A, Q}, lambda_0) and `update` is unused (the consensus filters use the full rows).
  ActorEstimator(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q, double lambda_0,
                 KalmanUpdate update, const NetworkOptions& network, int node_id);

  EstimationMode mode() const { return mode_; }
  bool centralized() const { return mode_ == EstimationMode::kCentralized; }
  // (5.3)-(5.4) for the filter the actor owns (in network modes: its node's Predict, which must
  // come before the network step's BeginStep).
  void Predict();
  // Centralized only: the measurement update from the reports' rows (kalman.h). Aborts in a
  // network mode, where the actor fuses nothing itself.
  void Update(const Eigen::MatrixXd& h, const Eigen::VectorXd& y, double sigma,
              const std::vector<int>& assigned);

  const Eigen::VectorXd& theta() const;
  const Eigen::MatrixXd& covariance() const;
  const Eigen::MatrixXd& a() const { return a_; }
  // The actor's network node (network modes; aborts in centralized).
  NetworkNode& node();
  const NetworkNode& node() const;

 private:
  EstimationMode mode_;
  Eigen::MatrixXd a_;
  std::optional<KalmanFilter> kf_;
  std::optional<NetworkNode> node_;
};

}  // namespace ipas::estimation
