// The 2-D orthonormal Haar transform of Appendix A and, computed literally with it, the
// vehicle-centric approximation (4.4)-(4.6): transform, zero the details outside the window,
// transform back. The planner itself never runs the transform; it works on block means
// (multires_decomposition.cc), which equal this approximation on every cell.
#include <stdexcept>
#include <string>

#include "planning/multires.h"
#include "planning/multires_internal.h"

namespace ipas::planning {
namespace {

using multires_detail::Significance;

// log2(n) when n is a power of two >= 1, else -1.
int ExactLog2(long n) {
  if (n < 1) return -1;
  int k = 0;
  while ((1L << k) < n) ++k;
  return (1L << k) == n ? k : -1;
}

void CheckHaarInput(const Eigen::MatrixXd& m, int levels, const char* who) {
  const int k = m.rows() == m.cols() ? ExactLog2(m.rows()) : -1;
  if (k < 0 || levels < 0 || levels > k) {
    throw std::invalid_argument(std::string(who) + ": need a square 2^k x 2^k input with 0 <= " +
                                "levels <= k, got " + std::to_string(m.rows()) + " x " +
                                std::to_string(m.cols()) + " and levels " +
                                std::to_string(levels));
  }
}

}  // namespace

Eigen::MatrixXd HaarForward(const Eigen::MatrixXd& image, int levels) {
  CheckHaarInput(image, levels, "HaarForward");
  Eigen::MatrixXd out = image;
  Eigen::MatrixXd tmp(image.rows(), image.cols());
  for (long size = image.rows(), lev = 0; lev < levels; ++lev, size /= 2) {
    const long h = size / 2;
    for (long r = 0; r < h; ++r) {
      for (long c = 0; c < h; ++c) {
        const double a = out(2 * r, 2 * c), b = out(2 * r, 2 * c + 1);
        const double cc = out(2 * r + 1, 2 * c), d = out(2 * r + 1, 2 * c + 1);
        tmp(r, c) = 0.5 * (a + b + cc + d);
        tmp(r, h + c) = 0.5 * (a - b + cc - d);
        tmp(h + r, c) = 0.5 * (a + b - cc - d);
        tmp(h + r, h + c) = 0.5 * (a - b - cc + d);
      }
    }
    out.topLeftCorner(size, size) = tmp.topLeftCorner(size, size);
  }
  return out;
}

Eigen::MatrixXd HaarInverse(const Eigen::MatrixXd& coeffs, int levels) {
  CheckHaarInput(coeffs, levels, "HaarInverse");
  Eigen::MatrixXd out = coeffs;
  Eigen::MatrixXd tmp(coeffs.rows(), coeffs.cols());
  for (long lev = levels; lev >= 1; --lev) {
    const long size = coeffs.rows() >> (lev - 1);
    const long h = size / 2;
    for (long r = 0; r < h; ++r) {
      for (long c = 0; c < h; ++c) {
        const double s = out(r, c), x = out(r, h + c);
        const double y = out(h + r, c), z = out(h + r, h + c);
        tmp(2 * r, 2 * c) = 0.5 * (s + x + y + z);
        tmp(2 * r, 2 * c + 1) = 0.5 * (s - x + y - z);
        tmp(2 * r + 1, 2 * c) = 0.5 * (s + x - y - z);
        tmp(2 * r + 1, 2 * c + 1) = 0.5 * (s - x - y + z);
      }
    }
    out.topLeftCorner(size, size) = tmp.topLeftCorner(size, size);
  }
  return out;
}

Eigen::MatrixXd VehicleCentricApproximation(const Eigen::MatrixXd& image,
                                            const std::vector<int>& window, int vehicle) {
  const int depth = image.rows() == image.cols() ? ExactLog2(image.rows()) : -1;
  if (depth < 1) throw std::invalid_argument("VehicleCentricApproximation: need 2^D x 2^D");
  const int n = 1 << depth;
  if (vehicle < 0 || vehicle >= n * n) {
    throw std::invalid_argument("VehicleCentricApproximation: vehicle " +
                                std::to_string(vehicle) + " off the grid");
  }
  const Significance sig(depth, ResolvedWindow(depth, window), vehicle % n, vehicle / n);
  Eigen::MatrixXd coeffs = HaarForward(image, depth);
  for (int q = 1; q <= depth; ++q) {
    const int h = n >> q;
    for (int l = 0; l < h; ++l) {
      for (int k = 0; k < h; ++k) {
        if (sig.Kept(q, k, l)) continue;  // (4.5)
        coeffs(l, h + k) = 0.0;
        coeffs(h + l, k) = 0.0;
        coeffs(h + l, h + k) = 0.0;
      }
    }
  }
  return HaarInverse(coeffs, depth);
}

}  // namespace ipas::planning
