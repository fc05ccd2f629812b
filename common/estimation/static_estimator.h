// Static threat-parameter estimator of Sec. 2.3: estimates only the identified
// parameters (2.5); unidentified ones keep the optimistic prior 0 with variance lambda_0.
// Pure Eigen; no planning, no DDS.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace ipas::estimation {

enum class UpdateForm {
  // Information (recursive least-squares) form over every measurement so far, restricted to the
  // identified set I:  Y_II = I/lambda_0 + sum_k h_kI h_kI^T / sigma^2,  theta_I = Y_II^-1 b_I,
  // P_II = Y_II^-1. This is RLS started from P_0 = lambda_0 I (2.6)-(2.9 with T = I on I), and
  // equals the released code's batch weighted least squares on I up to the 1/lambda_0 prior.
  kInformation,
  // The dissertation's T-matrix update (2.6)-(2.9): each batch only updates the parameters the
  // sensors were placed for, with H_wp restricted to those columns.
  kTMatrix,
};

class StaticEstimator {
 public:
  // Preconditions: n_p >= 1, lambda_0 > 0.
  StaticEstimator(int n_p, double lambda_0, UpdateForm form);

  int n_p() const { return n_p_; }
  UpdateForm form() const { return form_; }
  double lambda_0() const { return lambda_0_; }

  // (2.5) I := I u {n}. Indices outside [0, n_p) are ignored (a sensor outside every support).
  void Identify(int n);
  bool IsIdentified(int n) const { return identified_[n]; }
  std::vector<int> IdentifiedList() const;
  int NumIdentified() const;

  // One batch of measurements (one iteration's placement). Row k of h is Phi(x_{s_k})^T,
  // y[k] = z_k - B (measurement minus the known offset), noise std sigma > 0. For kTMatrix,
  // assigned[k] is the basis m_k sensor k was placed for (-1: the sensor updates nothing).
  void AddBatch(const Eigen::MatrixXd& h, const Eigen::VectorXd& y, double sigma,
                const std::vector<int>& assigned);

  // Current mean and covariance over all n_p parameters (solved lazily for kInformation).
  const Eigen::VectorXd& theta();
  const Eigen::MatrixXd& covariance();
  // Information matrix P^-1 (for the information-form criterion (2.19)-(2.21)).
  Eigen::MatrixXd information();

 private:
  void Solve();

  int n_p_;
  double lambda_0_;
  UpdateForm form_;
  std::vector<bool> identified_;
  // Information form: accumulated sum h h^T / sigma^2 and sum h y / sigma^2 over all parameters,
  // so a basis identified later is estimated from every earlier measurement too.
  Eigen::MatrixXd y_full_;
  Eigen::VectorXd b_full_;
  bool dirty_ = false;
  Eigen::VectorXd theta_;
  Eigen::MatrixXd p_;
};

}  // namespace ipas::estimation
