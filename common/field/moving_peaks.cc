// The chapter 3 moving-peaks threat field (3.1) and the released study script's peaks.
#include "field/moving_peaks.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "util/rng.h"

namespace ipas::field {

namespace {

constexpr double kInvSqrt2Pi = 0.39894228040143267794;  // 1 / sqrt(2 pi)

// A peak narrower than this fraction of the spacing is evaluated point by point (see
// GaussianAxis).
constexpr double kDirectBelowSpacing = 0.1;

// A peak at one time: w_n(t) times the kernel's constant, centre, and 2 sigma^2 per axis.
struct PeakAt {
  double scaled_w, mx, my, two_s2x, two_s2y;
};

// f[k] = exp(-(x0 + k delta - m)^2 / two_s2), k = 0..n-1, with few exponentials: from the point
// nearest m outwards, f[k+1] = f[k] r_k with r_{k+1} = r_k exp(-delta^2 / s^2), restarted from
// a direct exponential every kRestart points so the relative error stays a few ulp. Moving away
// from the centre every factor is <= 1, so nothing overflows; underflow to 0 is correct.
// A peak much narrower than the spacing (or of zero spread, where the ratios would be
// -inf - -inf) is evaluated point by point, which keeps IEEE's exp(-d^2 / 0) as it is.
void GaussianAxis(double x0, double delta, int n, double m, double two_s2, double* f) {
  constexpr int kRestart = 8;
  auto a = [&](double k) {
    const double d = x0 + k * delta - m;
    return -(d * d) / two_s2;
  };
  const double narrow = kDirectBelowSpacing * delta;
  if (!(two_s2 > 2.0 * narrow * narrow)) {
    for (int k = 0; k < n; ++k) f[k] = std::exp(a(k));
    return;
  }
  const double q = std::exp(-2.0 * delta * delta / two_s2);
  const int k0 = std::clamp(static_cast<int>(std::lround((m - x0) / delta)), 0, n - 1);
  double e = 0.0, r = 0.0;
  for (int k = k0; k < n; ++k) {
    if ((k - k0) % kRestart == 0) {
      e = std::exp(a(k));
      r = std::exp(a(k + 1) - a(k));
    } else {
      e *= r;
      r *= q;
    }
    f[k] = e;
  }
  for (int k = k0 - 1; k >= 0; --k) {
    if ((k0 - 1 - k) % kRestart == 0) {
      e = std::exp(a(k));
      r = std::exp(a(k - 1) - a(k));
    } else {
      e *= r;
      r *= q;
    }
    f[k] = e;
  }
}

PeakAt Evaluate(const Peak& p, double t, PeakKernel kernel) {
  const Eigen::Vector2d mu = p.mu0 + p.mu1 * t;           // mu_n(t) = mu_n0 + mu_n1 t
  const Eigen::Vector2d sigma = p.sigma0 + p.sigma1 * t;  // Sigma_n(t) = Sigma_n0 + Sigma_n1 t
  const double w = p.w0 + p.w1 * t;
  if (kernel == PeakKernel::kPerAxis) {
    return {w, mu.x(), mu.y(), 2.0 * (sigma.x() * sigma.x()), 2.0 * (sigma.y() * sigma.y())};
  }
  const double two_s2 = 2.0 * sigma.squaredNorm();
  return {w * kInvSqrt2Pi, mu.x(), mu.y(), two_s2, two_s2};
}

}  // namespace

double MovingPeaksField::Value(const Eigen::Vector2d& x, double t) const {
  double c = 0.0;
  for (const Peak& p : peaks_) {
    const PeakAt q = Evaluate(p, t, kernel_);
    const double dx = x.x() - q.mx, dy = x.y() - q.my;
    c += q.scaled_w * std::exp(-(dx * dx) / q.two_s2x - (dy * dy) / q.two_s2y);  // (3.1)
  }
  return c;
}

Eigen::MatrixXd MovingPeaksField::Sample(const Grid& grid, double t0, double t_step,
                                         int n_layers) const {
  const int nr = grid.n_r(), n = grid.size();
  Eigen::MatrixXd out(std::max(n_layers, 0), n);
  // Both kernels factor over the axes: exp(-dx^2 / 2s_x^2 - dy^2 / 2s_y^2) =
  // exp(-dx^2 / 2s_x^2) exp(-dy^2 / 2s_y^2), so a layer costs a few exponentials per peak, not
  // N_G.
  // Four peaks share one pass over the layer, so the layer is loaded and stored a quarter as
  // often (the pass is bound by memory traffic, not arithmetic).
  const int np = static_cast<int>(peaks_.size());
  const int padded = (np + 3) / 4 * 4;
  std::vector<double> fx(static_cast<std::size_t>(padded) * nr, 0.0);
  std::vector<double> ay(static_cast<std::size_t>(padded) * nr, 0.0);  // w_n(t) phi_y / sqrt(2 pi)
  Eigen::RowVectorXd layer(n);
  for (int j = 0; j < n_layers; ++j) {
    const double t = t0 + j * t_step;
    for (int k = 0; k < np; ++k) {
      const PeakAt q = Evaluate(peaks_[k], t, kernel_);
      double* fxk = fx.data() + static_cast<std::size_t>(k) * nr;
      double* ayk = ay.data() + static_cast<std::size_t>(k) * nr;
      GaussianAxis(grid.lo(), grid.delta(), nr, q.mx, q.two_s2x, fxk);
      GaussianAxis(grid.lo(), grid.delta(), nr, q.my, q.two_s2y, ayk);
      for (int row = 0; row < nr; ++row) ayk[row] *= q.scaled_w;
    }
    layer.setZero();
    for (int row = 0; row < nr; ++row) {
      double* dst = layer.data() + static_cast<std::size_t>(row) * nr;
      for (int k = 0; k < padded; k += 4) {
        const double a0 = ay[(k + 0) * nr + row], a1 = ay[(k + 1) * nr + row];
        const double a2 = ay[(k + 2) * nr + row], a3 = ay[(k + 3) * nr + row];
        if (a0 == 0.0 && a1 == 0.0 && a2 == 0.0 && a3 == 0.0) continue;
        const double* f0 = fx.data() + static_cast<std::size_t>(k) * nr;
        const double* f1 = f0 + nr;
        const double* f2 = f1 + nr;
        const double* f3 = f2 + nr;
        for (int col = 0; col < nr; ++col)
          dst[col] += a0 * f0[col] + a1 * f1[col] + a2 * f2[col] + a3 * f3[col];
      }
    }
    out.row(j) = layer;
  }
  return out;
}

MovingPeaksField MovingPeaksField::ReleasedStudy(
    const Eigen::Matrix<double, 5, Eigen::Dynamic>& initial,
    const Eigen::Matrix<double, 5, Eigen::Dynamic>& final, double t_final_s) {
  const Eigen::Matrix<double, 5, Eigen::Dynamic> rate = (final - initial) / t_final_s;
  std::vector<Peak> peaks(static_cast<std::size_t>(initial.cols()));
  for (int k = 0; k < initial.cols(); ++k) {
    Peak& p = peaks[static_cast<std::size_t>(k)];
    p.w0 = initial(0, k);
    p.w1 = rate(0, k);
    // Axes exchanged: their (mu_x, mu_y, sigma_x, sigma_y) is our (mu_y, mu_x, sigma_y, sigma_x).
    p.mu0 = {initial(2, k), initial(1, k)};
    p.mu1 = {rate(2, k), rate(1, k)};
    p.sigma0 = {initial(4, k), initial(3, k)};
    p.sigma1 = {rate(4, k), rate(3, k)};
  }
  return MovingPeaksField(std::move(peaks), PeakKernel::kPerAxis);
}

MovingPeaksField MovingPeaksField::RandomReleasedStudy(int n_peaks, double lo, double hi,
                                                       double t_final_s, std::uint64_t seed) {
  util::Rng rng(seed);
  const double half = 0.5 * (hi - lo), mid = 0.5 * (hi + lo), spread = 0.25 * half;
  const int n = std::max(n_peaks, 0);
  auto draw = [&] {
    Eigen::Matrix<double, 5, Eigen::Dynamic> c(5, n);
    c.row(0).setOnes();
    for (int k = 0; k < n; ++k)
      for (int r = 1; r <= 2; ++r) c(r, k) = mid + half * (2.0 * rng.Uniform() - 1.0);
    for (int k = 0; k < n; ++k)
      for (int r = 3; r <= 4; ++r) c(r, k) = spread * (2.0 * rng.Uniform() - 1.0);
    return c;
  };
  const Eigen::Matrix<double, 5, Eigen::Dynamic> initial = draw();
  return ReleasedStudy(initial, draw(), t_final_s);
}

void RescaleTo(Eigen::MatrixXd& m, double lo, double hi) {
  if (m.size() == 0) return;
  const double mn = m.minCoeff(), mx = m.maxCoeff();
  if (!(mx > mn)) {
    m.setConstant(lo);  // a flat field has no range to stretch: every entry becomes lo
    return;
  }
  const double scale = (hi - lo) / (mx - mn);
  m = ((m.array() - mn) * scale + lo).matrix();
}

}  // namespace ipas::field
