// Workspace grid and its 4-connected graph (Sec. 2.1). Pure geometry: no estimation, no DDS.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace ipas::field {

// N_R x N_R points on the square [lo, hi]^2 including the boundary; vertex index is row-major
// with x fastest (v = row * N_R + col), so vertex 0 is the lower-left corner.
class Grid {
 public:
  Grid(int n_r, double lo = -1.0, double hi = 1.0);

  int n_r() const { return n_r_; }
  int size() const { return n_r_ * n_r_; }
  double lo() const { return lo_; }
  double hi() const { return hi_; }
  double delta() const { return delta_; }

  int Vertex(int col, int row) const { return row * n_r_ + col; }
  int Col(int v) const { return v % n_r_; }
  int Row(int v) const { return v / n_r_; }
  Eigen::Vector2d Position(int v) const {
    return {lo_ + delta_ * Col(v), lo_ + delta_ * Row(v)};
  }
  // All positions as a size() x 2 matrix.
  const Eigen::MatrixX2d& positions() const { return positions_; }

  // Nearest grid vertex to a point (ties: lower index). Points outside are clamped.
  int Nearest(const Eigen::Vector2d& x) const;
  // Up to four neighbours of v (4-connectivity); returns the count written to out.
  int Neighbours(int v, std::array<int, 4>& out) const;
  // Grid (Manhattan) distance in steps.
  int ManhattanSteps(int a, int b) const;

 private:
  int n_r_;
  double lo_, hi_, delta_;
  Eigen::MatrixX2d positions_;
};

}  // namespace ipas::field
