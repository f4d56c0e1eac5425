#include "solver/mps/neighbour_search.hpp"

#include "solver/common/error.hpp"

#include <algorithm>
#include <cmath>

namespace rbc::mps {

NeighbourSearch::NeighbourSearch(double cutoff_m, double periodic_length_m)
    : cutoff_m_(cutoff_m), length_m_(periodic_length_m), cells_x_(0) {
  rbc::require(cutoff_m > 0.0 && std::isfinite(cutoff_m), "neighbour search: cutoff must be > 0, got ", cutoff_m);
  rbc::require(periodic_length_m >= 3.0 * cutoff_m, "neighbour search: periodic length ", periodic_length_m,
               " m must be at least three cutoffs (", 3.0 * cutoff_m, " m)");
  cells_x_ = static_cast<int>(std::floor(periodic_length_m / cutoff_m));
}

Eigen::Vector2d NeighbourSearch::minimum_image(Eigen::Vector2d d) const {
  d.x() -= length_m_ * std::round(d.x() / length_m_);
  return d;
}

void NeighbourSearch::rebuild(const Eigen::Matrix2Xd& position_m) {
  const int n = static_cast<int>(position_m.cols());
  pairs_.clear();
  if (n == 0) return;
  rbc::ensure_numerics(position_m.allFinite(), "neighbour search: non-finite particle position");
  const double y_min = position_m.row(1).minCoeff();
  const double y_max = position_m.row(1).maxCoeff();
  const int cells_y = static_cast<int>(std::floor((y_max - y_min) / cutoff_m_)) + 1;
  const double cell_width = length_m_ / cells_x_;
  const int n_cells = cells_x_ * cells_y;

  // Counting sort of the particles by cell.
  cell_of_.resize(static_cast<std::size_t>(n));
  cell_start_.assign(static_cast<std::size_t>(n_cells) + 1, 0);
  for (int k = 0; k < n; ++k) {
    double x = std::fmod(position_m(0, k), length_m_);
    if (x < 0.0) x += length_m_;
    const int cx = std::min(cells_x_ - 1, static_cast<int>(x / cell_width));
    const int cy = std::min(cells_y - 1, static_cast<int>((position_m(1, k) - y_min) / cutoff_m_));
    const int c = cy * cells_x_ + cx;
    cell_of_[static_cast<std::size_t>(k)] = c;
    ++cell_start_[static_cast<std::size_t>(c) + 1];
  }
  for (int c = 0; c < n_cells; ++c) cell_start_[static_cast<std::size_t>(c) + 1] += cell_start_[static_cast<std::size_t>(c)];
  sorted_.resize(static_cast<std::size_t>(n));
  {
    std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (int k = 0; k < n; ++k) sorted_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of_[static_cast<std::size_t>(k)])]++)] = k;
  }

  const double cutoff2 = cutoff_m_ * cutoff_m_;
  auto check = [&](int a, int b) {
    Eigen::Vector2d d = position_m.col(b) - position_m.col(a);
    d.x() -= length_m_ * std::round(d.x() / length_m_);
    const double r2 = d.squaredNorm();
    if (r2 < cutoff2) {
      if (a < b) pairs_.push_back({a, b, d, std::sqrt(r2)});
      else pairs_.push_back({b, a, -d, std::sqrt(r2)});
    }
  };
  // Half stencil: the cell itself (pairs within), then right, upper-left, upper, upper-right.
  static constexpr int stencil[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
  for (int cy = 0; cy < cells_y; ++cy) {
    for (int cx = 0; cx < cells_x_; ++cx) {
      const int c = cy * cells_x_ + cx;
      const int begin = cell_start_[static_cast<std::size_t>(c)];
      const int end = cell_start_[static_cast<std::size_t>(c) + 1];
      for (int s = begin; s < end; ++s)
        for (int t = s + 1; t < end; ++t) check(sorted_[static_cast<std::size_t>(s)], sorted_[static_cast<std::size_t>(t)]);
      for (const auto& off : stencil) {
        const int ny = cy + off[1];
        if (ny >= cells_y) continue;
        const int nx = (cx + off[0] + cells_x_) % cells_x_;
        const int nc = ny * cells_x_ + nx;
        const int nbegin = cell_start_[static_cast<std::size_t>(nc)];
        const int nend = cell_start_[static_cast<std::size_t>(nc) + 1];
        for (int s = begin; s < end; ++s)
          for (int t = nbegin; t < nend; ++t) check(sorted_[static_cast<std::size_t>(s)], sorted_[static_cast<std::size_t>(t)]);
      }
    }
  }
}

} // namespace rbc::mps
