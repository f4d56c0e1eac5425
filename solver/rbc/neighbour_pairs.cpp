#include "solver/rbc/neighbour_pairs.hpp"

#include "solver/common/error.hpp"

#include <algorithm>
#include <cmath>

namespace rbc::coupled {

std::vector<Pair> find_pairs(const Eigen::Matrix2Xd& r, double cutoff, double period) {
  const int n = static_cast<int>(r.cols());
  const int ncx = static_cast<int>(std::floor(period / cutoff));
  ensure_numerics(ncx >= 3, "neighbour search: periodic length ", period, " is shorter than 3 cutoffs ", cutoff);
  const double cell_w = period / ncx;
  const double ymin = r.row(1).minCoeff();
  const int ncy = static_cast<int>(std::floor((r.row(1).maxCoeff() - ymin) / cutoff)) + 1;
  ensure_numerics(std::isfinite(ymin) && ncy > 0 && ncy < 1000000, "neighbour search: non-finite positions");
  auto cell_of = [&](int k) {
    double x = std::fmod(r(0, k), period);
    if (x < 0) x += period;
    const int cx = std::min(ncx - 1, static_cast<int>(x / cell_w));
    const int cy = std::min(ncy - 1, static_cast<int>((r(1, k) - ymin) / cutoff));
    return cy * ncx + cx;
  };
  std::vector<int> start(static_cast<std::size_t>(ncx * ncy + 1), 0), cell(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) ++start[static_cast<std::size_t>((cell[static_cast<std::size_t>(k)] = cell_of(k)) + 1)];
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<int> sorted(static_cast<std::size_t>(n));
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int k = 0; k < n; ++k) sorted[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell[static_cast<std::size_t>(k)])]++)] = k;
  }
  std::vector<Pair> pairs;
  pairs.reserve(static_cast<std::size_t>(n) * 16);
  const double c2 = cutoff * cutoff;
  for (int i = 0; i < n; ++i) {
    const int ci = cell[static_cast<std::size_t>(i)];
    const int cx = ci % ncx, cy = ci / ncx;
    for (int dy = -1; dy <= 1; ++dy) {
      const int y = cy + dy;
      if (y < 0 || y >= ncy) continue;
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = (cx + dx + ncx) % ncx;
        const int c = y * ncx + x;
        for (int s = start[static_cast<std::size_t>(c)]; s < start[static_cast<std::size_t>(c) + 1]; ++s) {
          const int j = sorted[static_cast<std::size_t>(s)];
          if (j <= i) continue;
          Eigen::Vector2d d = r.col(j) - r.col(i);
          d.x() -= period * std::round(d.x() / period);
          const double d2 = d.squaredNorm();
          if (d2 < c2 && d2 > 0.0) pairs.push_back({i, j, d, std::sqrt(d2)});
          else if (d2 == 0.0) ensure_numerics(false, "particles ", i, " and ", j, " coincide");
        }
      }
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  return pairs;
}

} // namespace rbc::coupled
