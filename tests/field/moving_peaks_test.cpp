#include "field/moving_peaks.h"

#include <gtest/gtest.h>

#include <cmath>

#include "util/rng.h"

namespace ipas::field {
namespace {

constexpr double kValueTol = 1e-15;
constexpr double kRelTol = 1e-12;
constexpr double kInvSqrt2Pi = 0.3989422804014327;

// (3.1) written out term by term, independently of the class.
double ClosedForm(const std::vector<Peak>& peaks, double x, double y, double t) {
  double c = 0.0;
  for (const Peak& p : peaks) {
    const double mx = p.mu0.x() + p.mu1.x() * t, my = p.mu0.y() + p.mu1.y() * t;
    const double sx = p.sigma0.x() + p.sigma1.x() * t, sy = p.sigma0.y() + p.sigma1.y() * t;
    const double norm2 = sx * sx + sy * sy;  // |Sigma_n(t)|^2, the 2-norm
    const double w = p.w0 + p.w1 * t;
    c += w / std::sqrt(2.0 * M_PI) *
         std::exp(-((x - mx) * (x - mx) + (y - my) * (y - my)) / (2.0 * norm2));
  }
  return c;
}

// (3.1) with the released study code's per-axis kernel, as threat_field_args.m writes it.
double PerAxisClosedForm(const std::vector<Peak>& peaks, double x, double y, double t) {
  double c = 0.0;
  for (const Peak& p : peaks) {
    const double mx = p.mu0.x() + p.mu1.x() * t, my = p.mu0.y() + p.mu1.y() * t;
    const double sx = p.sigma0.x() + p.sigma1.x() * t, sy = p.sigma0.y() + p.sigma1.y() * t;
    c += (p.w0 + p.w1 * t) *
         std::exp(-((x - mx) * (x - mx)) / (2 * sx * sx) - ((y - my) * (y - my)) / (2 * sy * sy));
  }
  return c;
}

std::vector<Peak> RandomIsotropicPeaks(int n, util::Rng& rng) {
  std::vector<Peak> peaks(n);
  for (Peak& p : peaks) {
    p.mu0 = {rng.Uniform(-1, 1), rng.Uniform(-1, 1)};
    p.mu1 = {rng.Uniform(-0.25, 0.25), rng.Uniform(-0.25, 0.25)};
    p.sigma0 = {rng.Uniform(0.01, 0.5), rng.Uniform(0.01, 0.5)};
    p.sigma1 = {rng.Uniform(0, 0.5), rng.Uniform(0, 0.5)};
  }
  return peaks;
}

std::vector<Peak> TwoPeaks() {
  Peak a;
  a.mu0 = {0.5, -0.25};
  a.mu1 = {0.1, 0.2};
  a.sigma0 = {0.3, 0.4};
  a.sigma1 = {0.05, 0.0};
  a.w0 = 2.0;
  a.w1 = -0.5;
  Peak b;
  b.mu0 = {-3.0, 2.0};  // outside [-1, 1]^2
  b.mu1 = {0.0, -0.3};
  b.sigma0 = {1.0, 0.0};
  b.sigma1 = {0.0, 0.1};
  return {a, b};
}

TEST(MovingPeaksField, ValueAtAStillPeakCentreIsItsWeightOverSqrtTwoPi) {
  Peak p;
  p.mu0 = {1.0, 2.0};
  p.w0 = 3.0;
  const MovingPeaksField f({p});
  EXPECT_NEAR(f.Value({1.0, 2.0}, 0.0), 3.0 * kInvSqrt2Pi, kValueTol);
  // One |Sigma| away (|Sigma| = sqrt 2 for unit sigma_x, sigma_y): exp(-1/2).
  EXPECT_NEAR(f.Value({1.0 + std::sqrt(2.0), 2.0}, 7.0), 3.0 * kInvSqrt2Pi * std::exp(-0.5),
              kValueTol);
}

TEST(MovingPeaksField, ValueMatchesTheClosedFormForMovingSpreadingFadingPeaks) {
  const std::vector<Peak> peaks = TwoPeaks();
  const MovingPeaksField f(peaks);
  util::Rng rng(3);
  for (int k = 0; k < 200; ++k) {
    const double x = rng.Uniform(-2, 2), y = rng.Uniform(-2, 2), t = rng.Uniform(0, 3);
    const double want = ClosedForm(peaks, x, y, t);
    EXPECT_NEAR(f.Value({x, y}, t), want, kRelTol * std::abs(want) + kValueTol);
  }
  // The first peak's weight 2 - 0.5 t has faded at t = 4: only the second remains.
  Peak only_b = peaks[1];
  EXPECT_NEAR(f.Value({0.5, 0.5}, 4.0), ClosedForm({only_b}, 0.5, 0.5, 4.0), kValueTol);
}

TEST(MovingPeaksField, SampleEqualsTheClosedFormAtEveryGridPointAndLayer) {
  for (int n_r : {2, 7, 40}) {
    const Grid grid(n_r, -1.0, 1.0);
    for (std::uint64_t seed : {1u, 2u}) {
      util::Rng rng(seed);
      std::vector<Peak> peaks = RandomIsotropicPeaks(9, rng);
      // A needle in a corner first: its factor underflows to 0 on most rows, which must not
      // hide the peaks that share its pass.
      Peak needle;
      needle.mu0 = {-1.0, -1.0};
      needle.sigma0 = {0.003, 0.003};
      peaks.insert(peaks.begin(), needle);
      peaks.push_back(TwoPeaks()[0]);
      peaks.push_back(TwoPeaks()[1]);
      const MovingPeaksField f(peaks);
      const double t0 = 0.25, t_step = 0.1;
      const int n_layers = 12;
      const Eigen::MatrixXd c = f.Sample(grid, t0, t_step, n_layers);
      ASSERT_EQ(c.rows(), n_layers);
      ASSERT_EQ(c.cols(), grid.size());
      double worst = 0.0;
      for (int j = 0; j < n_layers; ++j)
        for (int v = 0; v < grid.size(); ++v) {
          const Eigen::Vector2d x = grid.Position(v);
          const double want = ClosedForm(peaks, x.x(), x.y(), t0 + j * t_step);
          worst = std::max(worst, std::abs(c(j, v) - want) / std::max(want, 1e-300));
        }
      EXPECT_LT(worst, kRelTol) << "n_r=" << n_r << " seed=" << seed;
    }
  }
}

TEST(MovingPeaksField, PerAxisSampleEqualsTheClosedFormAsSpreadsPassThroughZero) {
  const Grid grid(40, -10.0, 10.0);
  util::Rng rng(9);
  std::vector<Peak> peaks(12);
  for (Peak& p : peaks) {
    p.mu0 = {rng.Uniform(-10, 10), rng.Uniform(-10, 10)};
    p.mu1 = {rng.Uniform(-0.2, 0.2), rng.Uniform(-0.2, 0.2)};
    // Opposite signs at the two ends: each spread crosses zero inside the window.
    p.sigma0 = {rng.Uniform(0.5, 2.5), -rng.Uniform(0.5, 2.5)};
    p.sigma1 = {-rng.Uniform(0.01, 0.05), rng.Uniform(0.01, 0.05)};
  }
  const MovingPeaksField f(peaks, PeakKernel::kPerAxis);
  const double t_step = grid.delta();
  const Eigen::MatrixXd c = f.Sample(grid, 0.0, t_step, 196);
  double worst = 0.0;
  for (int j = 0; j < c.rows(); ++j)
    for (int v = 0; v < grid.size(); ++v) {
      const Eigen::Vector2d x = grid.Position(v);
      const double want = PerAxisClosedForm(peaks, x.x(), x.y(), j * t_step);
      worst = std::max(worst, std::abs(c(j, v) - want) / std::max(want, 1e-300));
      if (v % 97 == 0) EXPECT_NEAR(f.Value(x, j * t_step), want, kRelTol * want + kValueTol);
    }
  EXPECT_LT(worst, kRelTol);
}

TEST(MovingPeaksField, AnExactlyZeroSpreadIsZeroOffItsCentreLineAndNaNOnIt) {
  // The released code's exp(-d^2 / (2 * 0^2)): exp(-inf) = 0 for d != 0, exp(-0/0) = NaN.
  const Grid grid(5, -2.0, 2.0);  // x in {-2, -1, 0, 1, 2}
  Peak p;
  p.mu0 = {0.0, 0.5};
  p.sigma0 = {1.0, 1.0};
  p.sigma1 = {-1.0, 0.0};  // sigma_x = 0 at t = 1
  const MovingPeaksField f({p}, PeakKernel::kPerAxis);
  const Eigen::MatrixXd c = f.Sample(grid, 0.0, 1.0, 2);
  for (int v = 0; v < grid.size(); ++v) {
    const Eigen::Vector2d x = grid.Position(v);
    if (x.x() == 0.0) {
      EXPECT_TRUE(std::isnan(c(1, v))) << v;
      EXPECT_TRUE(std::isnan(f.Value(x, 1.0))) << v;
    } else {
      EXPECT_EQ(c(1, v), 0.0) << v;
      EXPECT_EQ(f.Value(x, 1.0), 0.0) << v;
    }
    EXPECT_NEAR(c(0, v), PerAxisClosedForm({p}, x.x(), x.y(), 0.0), kValueTol);
  }
}

TEST(MovingPeaksField, ReleasedStudyMovesLinearlyAndExchangesTheAxes) {
  // Rows: weight, mu_x, mu_y, sigma_x, sigma_y, as in the released script.
  Eigen::Matrix<double, 5, Eigen::Dynamic> initial(5, 1), final(5, 1);
  initial << 1.0, 3.0, -4.0, 1.5, -0.5;
  final << 1.0, -1.0, 6.0, -2.5, 2.0;
  const MovingPeaksField f = MovingPeaksField::ReleasedStudy(initial, final, 100.0);
  ASSERT_EQ(f.peaks().size(), 1u);
  EXPECT_EQ(f.kernel(), PeakKernel::kPerAxis);
  for (double t : {0.0, 37.0, 100.0}) {
    const double a = t / 100.0;
    const double mux = 3.0 + a * (-1.0 - 3.0), muy = -4.0 + a * (6.0 + 4.0);
    const double sx = 1.5 + a * (-2.5 - 1.5), sy = -0.5 + a * (2.0 + 0.5);
    // Their value at (x, y) = (X, Y) is ours at (Y, X).
    const double X = 0.7, Y = -1.3;
    const double theirs = std::exp(-((X - mux) * (X - mux)) / (2 * sx * sx) -
                                   ((Y - muy) * (Y - muy)) / (2 * sy * sy));
    EXPECT_NEAR(f.Value({Y, X}, t), theirs, 1e-14) << t;
  }
}

TEST(MovingPeaksField, RandomReleasedStudyDrawsBothEndsFromTheScriptsRanges) {
  const double lo = -10.0, hi = 10.0, t_final = 100.0, spread = 2.5;
  const MovingPeaksField f = MovingPeaksField::RandomReleasedStudy(40, lo, hi, t_final, 77);
  ASSERT_EQ(f.peaks().size(), 40u);
  EXPECT_EQ(f.kernel(), PeakKernel::kPerAxis);
  double abs_spread_sum = 0.0;
  int crossings = 0;
  for (const Peak& p : f.peaks()) {
    for (int a = 0; a < 2; ++a) {
      for (double t : {0.0, t_final}) {
        const double mu = p.mu0[a] + p.mu1[a] * t, sigma = p.sigma0[a] + p.sigma1[a] * t;
        EXPECT_GE(mu, lo - 1e-12);
        EXPECT_LE(mu, hi + 1e-12);
        EXPECT_LE(std::abs(sigma), spread + 1e-12);
        abs_spread_sum += std::abs(sigma);
      }
      crossings += p.sigma0[a] * (p.sigma0[a] + p.sigma1[a] * t_final) < 0.0;
    }
    EXPECT_EQ(p.w0, 1.0);
    EXPECT_EQ(p.w1, 0.0);
  }
  EXPECT_NEAR(abs_spread_sum / 160, spread / 2, 0.3);  // |U(-2.5, 2.5)|: mean 1.25
  EXPECT_GT(crossings, 20);  // opposite signs at the two ends: half the 80 spreads on average
  EXPECT_LT(crossings, 60);
  EXPECT_EQ(MovingPeaksField::RandomReleasedStudy(40, lo, hi, t_final, 77).peaks()[13].mu0,
            f.peaks()[13].mu0);
  EXPECT_NE(MovingPeaksField::RandomReleasedStudy(40, lo, hi, t_final, 78).peaks()[13].mu0,
            f.peaks()[13].mu0);
}

TEST(RescaleTo, MapsTheRangeAffinelyOntoTheBounds) {
  util::Rng rng(5);
  Eigen::MatrixXd m(7, 9);
  for (int i = 0; i < m.size(); ++i) m.data()[i] = rng.Uniform(-3.0, 8.0);
  const Eigen::MatrixXd before = m;
  const double mn = before.minCoeff(), mx = before.maxCoeff();
  RescaleTo(m, 0.07, 1.0);
  EXPECT_NEAR(m.minCoeff(), 0.07, kValueTol);
  EXPECT_NEAR(m.maxCoeff(), 1.0, kValueTol);
  for (int i = 0; i < m.size(); ++i)
    EXPECT_NEAR(m.data()[i], 0.07 + (before.data()[i] - mn) / (mx - mn) * 0.93, 1e-14);
  Eigen::MatrixXd flat = Eigen::MatrixXd::Constant(3, 3, 4.0);
  RescaleTo(flat, 0.2, 1.0);
  EXPECT_EQ(flat.minCoeff(), 0.2);
  EXPECT_EQ(flat.maxCoeff(), 0.2);
}

}  // namespace
}  // namespace ipas::field
