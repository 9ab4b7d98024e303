// Sums for 3-column least squares, accumulated as scalars: sum r r^T (symmetric, 6 values) and
// sum r * rhs. Serves as a scatter matrix (rhs 0) and as the normal equations A^T A x = A^T b.
// Eigen's generic 3x3 outer-product update was the hot spot of estimate() (PERFORMANCE.md).
#pragma once

#include <Eigen/Core>

namespace cgw::calib {

struct NormalEquations3 {
  double a00 = 0, a01 = 0, a02 = 0, a11 = 0, a12 = 0, a22 = 0, b0 = 0, b1 = 0, b2 = 0;

  void add(double r0, double r1, double r2, double rhs = 0.0) noexcept {
    a00 += r0 * r0;
    a01 += r0 * r1;
    a02 += r0 * r2;
    a11 += r1 * r1;
    a12 += r1 * r2;
    a22 += r2 * r2;
    b0 += r0 * rhs;
    b1 += r1 * rhs;
    b2 += r2 * rhs;
  }
  Eigen::Matrix3d a() const noexcept {
    Eigen::Matrix3d m;
    m << a00, a01, a02, a01, a11, a12, a02, a12, a22;
    return m;
  }
  Eigen::Vector3d b() const noexcept { return {b0, b1, b2}; }
};

}  // namespace cgw::calib
