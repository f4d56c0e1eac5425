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

void NeighbourSearch::set_near_cutoff(double near_cutoff_m) {
  rbc::require(near_cutoff_m > 0.0 && near_cutoff_m <= cutoff_m_, "neighbour search: near cutoff must be in (0, ",
               cutoff_m_, "] m, got ", near_cutoff_m);
  has_near_ = near_cutoff_m < cutoff_m_;
  near_cutoff_m_ = near_cutoff_m;
  near_pairs_.clear();
}

void NeighbourSearch::rebuild(const Eigen::Matrix2Xd& position_m) { list_pairs(position_m); }

void NeighbourSearch::list_pairs(const Eigen::Matrix2Xd& position_m) {
  const int n = static_cast<int>(position_m.cols());
  pairs_.clear();
  near_pairs_.clear();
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

  // Coordinates in cell order, with x wrapped into [0, L): the inner loops then read
  // contiguous memory, and a neighbour cell across the seam gets one constant x shift instead
  // of a per-pair minimum-image rounding.
  sorted_x_.resize(static_cast<std::size_t>(n));
  sorted_y_.resize(static_cast<std::size_t>(n));
  for (int s = 0; s < n; ++s) {
    const int k = sorted_[static_cast<std::size_t>(s)];
    double x = std::fmod(position_m(0, k), length_m_);
    if (x < 0.0) x += length_m_;
    sorted_x_[static_cast<std::size_t>(s)] = x;
    sorted_y_[static_cast<std::size_t>(s)] = position_m(1, k);
  }
  const std::size_t expected = pairs_.capacity();
  pairs_.reserve(expected > 0 ? expected : static_cast<std::size_t>(n) * 16);
  // The near list is filled as the pairs are found, in the same order (not by a second pass).
  const double near_cutoff = has_near_ ? near_cutoff_m_ : 0.0;

  const double cutoff2 = cutoff_m_ * cutoff_m_;
  const double* xs = sorted_x_.data();
  const double* ys = sorted_y_.data();
  const int* ids = sorted_.data();
  // dx = (x_b + image_shift) - x_a, computed as x_b - (x_a - image_shift).
  auto scan = [&](int begin, int end, int nbegin, int nend, double image_shift, bool same) {
    for (int s = begin; s < end; ++s) {
      const double xa = xs[s] - image_shift, ya = ys[s];
      const int a = ids[s];
      for (int t = same ? s + 1 : nbegin; t < nend; ++t) {
        const double dx = xs[t] - xa, dy = ys[t] - ya;
        const double r2 = dx * dx + dy * dy;
        if (r2 >= cutoff2) continue;
        const int b = ids[t];
        const double r = std::sqrt(r2);
        if (a < b) pairs_.push_back({Eigen::Vector2d(dx, dy), r, a, b});
        else pairs_.push_back({Eigen::Vector2d(-dx, -dy), r, b, a});
        if (r < near_cutoff) near_pairs_.push_back(pairs_.back());
      }
    }
  };
  // Half stencil: the cell itself (pairs within), then right, upper-left, upper, upper-right.
  static constexpr int stencil[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
  for (int cy = 0; cy < cells_y; ++cy) {
    for (int cx = 0; cx < cells_x_; ++cx) {
      const int c = cy * cells_x_ + cx;
      const int begin = cell_start_[static_cast<std::size_t>(c)];
      const int end = cell_start_[static_cast<std::size_t>(c) + 1];
      if (begin == end) continue;
      scan(begin, end, begin, end, 0.0, true);
      for (const auto& off : stencil) {
        const int ny = cy + off[1];
        if (ny >= cells_y) continue;
        int nx = cx + off[0];
        // image_shift: what to add to the neighbour cell's x to get its image next to this cell.
        double image_shift = 0.0;
        if (nx < 0) {
          nx += cells_x_;
          image_shift = -length_m_;
        } else if (nx >= cells_x_) {
          nx -= cells_x_;
          image_shift = length_m_;
        }
        const int nc = ny * cells_x_ + nx;
        scan(begin, end, cell_start_[static_cast<std::size_t>(nc)], cell_start_[static_cast<std::size_t>(nc) + 1],
             image_shift, false);
      }
    }
  }
}

void sort_pairs_by_index(std::vector<NeighbourPair>& pairs, int particle_count, std::vector<NeighbourPair>& scratch) {
  std::vector<int> start(static_cast<std::size_t>(particle_count) + 1);
  auto stable_pass = [&](auto key, const std::vector<NeighbourPair>& from, std::vector<NeighbourPair>& to) {
    std::fill(start.begin(), start.end(), 0);
    for (const auto& q : from) {
      const int k = key(q);
      rbc::ensure_numerics(k >= 0 && k < particle_count, "sort_pairs_by_index: particle index ", k, " outside [0, ",
                           particle_count, ")");
      ++start[static_cast<std::size_t>(k) + 1];
    }
    for (std::size_t k = 1; k < start.size(); ++k) start[k] += start[k - 1];
    to.resize(from.size());
    for (const auto& q : from) to[static_cast<std::size_t>(start[static_cast<std::size_t>(key(q))]++)] = q;
  };
  stable_pass([](const NeighbourPair& q) { return q.j; }, pairs, scratch);
  stable_pass([](const NeighbourPair& q) { return q.i; }, scratch, pairs);
}

} // namespace rbc::mps
