// The chapter 3 threat field (3.1): c(x, t) = sum_n w_n(t) phi_n(x, t) with moving, spreading
// Gaussian peaks, mu_n(t) = mu_n0 + mu_n1 t, Sigma_n(t) = Sigma_n0 + Sigma_n1 t, w_n(t) = w_n0 +
// w_n1 t, and an optional affine rescaling of the sampled field to [lo, hi] (released study
// code), and the peaks of the released Sec. 6.2.1 study script. Pure; no estimation.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "field/grid.h"

namespace ipas::field {

struct Peak {
  Eigen::Vector2d mu0 = Eigen::Vector2d::Zero(), mu1 = Eigen::Vector2d::Zero();
  Eigen::Vector2d sigma0 = Eigen::Vector2d::Ones(), sigma1 = Eigen::Vector2d::Zero();
  double w0 = 1.0, w1 = 0.0;
};

// The shape of phi_n in (3.1).
enum class PeakKernel {
  // phi_n = (1/sqrt(2 pi)) exp(-|x - mu_n(t)|^2 / (2 |Sigma_n(t)|^2)), |.| the 2-norm: (3.1) as
  // printed, one spread per peak.
  kIsotropic,
  // phi_n = exp(-(x - mu_nx)^2 / (2 sigma_nx^2) - (y - mu_ny)^2 / (2 sigma_ny^2)): the released
  // study code's threat_field_args.m, one spread per axis. Only the squares enter, so a spread
  // passing through zero narrows the peak to its centre line and widens it again; at exactly
  // zero the factor is exp(-d^2 / 0): 0 off the centre line and NaN on it, as in their code.
  kPerAxis,
};

class MovingPeaksField {
 public:
  explicit MovingPeaksField(std::vector<Peak> peaks, PeakKernel kernel = PeakKernel::kIsotropic)
      : peaks_(std::move(peaks)), kernel_(kernel) {}
  const std::vector<Peak>& peaks() const { return peaks_; }
  PeakKernel kernel() const { return kernel_; }

  // (3.1) with the kernel above.
  double Value(const Eigen::Vector2d& x, double t) const;

  // threat(j, v) = Value(x_v, t0 + j t_step), j = 0..n_layers-1.
  Eigen::MatrixXd Sample(const Grid& grid, double t0, double t_step, int n_layers) const;

  // The released Sec. 6.2.1 study script's field: per-axis peaks moving linearly from the
  // coefficient set `initial` at t = 0 to `final` at t_final_s (rate = (final - initial) /
  // t_final_s). Columns are peaks, rows as in the script: weight, mu_x, mu_y, sigma_x, sigma_y.
  // Their vertex m = i + N_R j (i fastest) carries the value at x = x_j, y = y_i (meshgrid
  // order: the field array's first index runs along y), ours at x = x_i, y = y_j, so each
  // peak's axes are exchanged here and the two tables agree vertex by vertex.
  // Precondition: both sets have the same number of columns; t_final_s > 0.
  static MovingPeaksField ReleasedStudy(const Eigen::Matrix<double, 5, Eigen::Dynamic>& initial,
                                        const Eigen::Matrix<double, 5, Eigen::Dynamic>& final,
                                        double t_final_s);

  // The released study script's random field on [lo, hi]^2 over [0, t_final_s]: the initial and
  // the final coefficient sets drawn alike, each peak weight 1, centre uniform over the
  // workspace, spread per axis uniform on +-0.25 (hi - lo) / 2; then ReleasedStudy. Our
  // generator (util::Rng), so the same law as theirs, not the same values.
  static MovingPeaksField RandomReleasedStudy(int n_peaks, double lo, double hi, double t_final_s,
                                              std::uint64_t seed);

 private:
  std::vector<Peak> peaks_;
  PeakKernel kernel_;
};

// Affine rescaling of every entry of m to [lo, hi] (released study code: [U(0, 0.1), 1]).
void RescaleTo(Eigen::MatrixXd& m, double lo, double hi);

}  // namespace ipas::field
