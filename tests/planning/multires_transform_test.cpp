// The Haar transform of Appendix A (multires_transform.cc): closed forms, perfect
// reconstruction, orthonormality, and refused inputs.
#include "planning/multires.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "util/rng.h"
#include "multires_testing.h"

namespace ipas::planning {
namespace {

using namespace multires_testing;

TEST(MultiresHaarTransform, TwoByTwoMatchesClosedForm) {
  Eigen::MatrixXd m(2, 2);
  m << 1.0, 2.0, 3.0, 5.0;  // a, b / c', d
  const Eigen::MatrixXd t = HaarForward(m, 1);
  EXPECT_NEAR(t(0, 0), (1 + 2 + 3 + 5) / 2.0, kCoeffTol);
  EXPECT_NEAR(t(0, 1), (1 - 2 + 3 - 5) / 2.0, kCoeffTol);
  EXPECT_NEAR(t(1, 0), (1 + 2 - 3 - 5) / 2.0, kCoeffTol);
  EXPECT_NEAR(t(1, 1), (1 - 2 - 3 + 5) / 2.0, kCoeffTol);
}

TEST(MultiresHaarTransform, FourByFourColumnRampMatchesHandComputation) {
  // image(r, c) = c. Level 1: approximations 4C + 1, column details -1, others 0; level 2 on
  // [[1, 5], [1, 5]]: approximation 6, column detail -4.
  Eigen::MatrixXd m(4, 4);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = c;
  Eigen::MatrixXd expected(4, 4);
  expected << 6, -4, -1, -1,  //
      0, 0, -1, -1,           //
      0, 0, 0, 0,             //
      0, 0, 0, 0;
  EXPECT_TRUE(HaarForward(m, 2).isApprox(expected, kCoeffTol))
      << HaarForward(m, 2);
  Eigen::MatrixXd one(4, 4);
  one << 1, 5, -1, -1,  //
      1, 5, -1, -1,     //
      0, 0, 0, 0,       //
      0, 0, 0, 0;
  EXPECT_TRUE(HaarForward(m, 1).isApprox(one, kCoeffTol)) << HaarForward(m, 1);
}

TEST(MultiresHaarTransform, ConstantImageHasOnlyTheApproximationCoefficient) {
  const Eigen::MatrixXd m = Eigen::MatrixXd::Constant(8, 8, 0.7);
  const Eigen::MatrixXd t = HaarForward(m, 3);
  EXPECT_NEAR(t(0, 0), 0.7 * 8.0, kCoeffTol);  // sum / sqrt(64)
  EXPECT_NEAR(t.cwiseAbs().sum() - std::abs(t(0, 0)), 0.0, kCoeffTol);
}

TEST(MultiresHaarTransform, ReconstructsPerfectlyAndPreservesEnergyAtEveryDepth) {
  util::Rng rng(7);
  for (int n : {2, 4, 8, 16}) {
    const Eigen::MatrixXd m = RandomImage(n, rng);
    const int k = static_cast<int>(std::lround(std::log2(n)));
    for (int levels = 0; levels <= k; ++levels) {
      const Eigen::MatrixXd t = HaarForward(m, levels);
      EXPECT_NEAR((HaarInverse(t, levels) - m).cwiseAbs().maxCoeff(), 0.0, kFieldTol)
          << "n " << n << " levels " << levels;
      EXPECT_NEAR(t.squaredNorm(), m.squaredNorm(), kFieldTol * m.squaredNorm());
    }
  }
}

TEST(MultiresHaarTransform, BasisImagesAreOrthonormal) {
  // The inverse transforms of unit coefficient vectors are the basis images; their Gram matrix
  // must be the identity.
  const int n = 4;
  std::vector<Eigen::MatrixXd> basis;
  for (int i = 0; i < n * n; ++i) {
    Eigen::MatrixXd e = Eigen::MatrixXd::Zero(n, n);
    e(i / n, i % n) = 1.0;
    basis.push_back(HaarInverse(e, 2));
  }
  for (int a = 0; a < n * n; ++a)
    for (int b = 0; b < n * n; ++b)
      EXPECT_NEAR(basis[a].cwiseProduct(basis[b]).sum(), a == b ? 1.0 : 0.0, kCoeffTol);
}

TEST(MultiresHaarTransform, RefusesNonDyadicInput) {
  EXPECT_THROW(HaarForward(Eigen::MatrixXd::Zero(6, 6), 1), std::invalid_argument);
  EXPECT_THROW(HaarForward(Eigen::MatrixXd::Zero(4, 4), 3), std::invalid_argument);
  EXPECT_THROW(HaarInverse(Eigen::MatrixXd::Zero(4, 8), 1), std::invalid_argument);
}

}  // namespace
}  // namespace ipas::planning
