// The Kalman filter of Sec. 5.2: predict (5.3)-(5.4) and the well-posed T-matrix
// measurement update (5.5)-(5.8), or, as an option, the textbook update with the full
// measurement row. The T-matrix update is shared with the static estimator's (2.6)-(2.9).
// Pure Eigen; no planning, no DDS.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace ipas::estimation {

// (5.5)-(5.8) / (2.6)-(2.9): rows of h are Phi(x_{s_k})^T, y[k] = z_k - B, assigned[k] the basis
// m_k sensor k serves (-1: the row is skipped). Only theta[m_k] move; P in Joseph form with the
// same gain K = T^T G, so it stays symmetric (see docs/ALGORITHMS.md).
void TMatrixUpdate(Eigen::VectorXd& theta, Eigen::MatrixXd& p, const Eigen::MatrixXd& h,
                   const Eigen::VectorXd& y, double sigma, const std::vector<int>& assigned);

// Textbook update with the full rows: K = P H^T (H P H^T + R)^-1, Joseph form.
void FullRowUpdate(Eigen::VectorXd& theta, Eigen::MatrixXd& p, const Eigen::MatrixXd& h,
                   const Eigen::VectorXd& y, double sigma);

enum class KalmanUpdate { kTMatrix, kFullRow };

class KalmanFilter {
 public:
  // (Sec. 5.2) Theta_0 = 0, P_0 = lambda_0 I.
  KalmanFilter(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q, double lambda_0,
               KalmanUpdate update);

  // (5.3) Theta^- = A Theta, (5.4) P^- = A P A^T + Q.
  void Predict();
  void Update(const Eigen::MatrixXd& h, const Eigen::VectorXd& y, double sigma,
              const std::vector<int>& assigned);

  const Eigen::VectorXd& theta() const { return theta_; }
  const Eigen::MatrixXd& covariance() const { return p_; }
  const Eigen::MatrixXd& a() const { return a_; }
  // Restores a state (checkpoints, tests).
  void Set(const Eigen::VectorXd& theta, const Eigen::MatrixXd& p) {
    theta_ = theta;
    p_ = p;
  }

 private:
  Eigen::MatrixXd a_, q_;
  KalmanUpdate update_;
  Eigen::VectorXd theta_;
  Eigen::MatrixXd p_;
};

}  // namespace ipas::estimation
