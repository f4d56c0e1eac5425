#pragma once
// What the coupled-step tests share: a small cell, a 3.8 x 1.3 um ellipse of 48 membrane particles
// with its turning angles as natural state (a cell that turns in shear, so factors age and shifts
// act), and a bit-for-bit comparison of particle arrays.
#include "solver/membrane/polygon.hpp"
#include "solver/membrane/shape_file.hpp"

#include <Eigen/Core>

#include <cmath>
#include <cstring>
#include <numbers>

namespace rbc::coupled::test_cells {

inline rbc::membrane::ShapeFile ellipse_shape() {
  Eigen::Matrix2Xd r(2, 48);
  for (int k = 0; k < 48; ++k) {
    const double t = 2 * std::numbers::pi * k / 48;
    r.col(k) = Eigen::Vector2d(3.8e-6 * std::cos(t), 1.3e-6 * std::sin(t));
  }
  return {r, rbc::membrane::turning_angles(r)};
}

inline bool same_bits(const Eigen::Matrix2Xd& a, const Eigen::Matrix2Xd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

} // namespace rbc::coupled::test_cells
