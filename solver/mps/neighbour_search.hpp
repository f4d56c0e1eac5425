#pragma once
// O(N) cell-list neighbour search, periodic in x (minimum image), unbounded in y. Cells are
// at least one cutoff wide, so every pair closer than the cutoff lies in the same or an
// adjacent cell; a half stencil lists each pair exactly once. Rebuilt every step (the
// particles of a shear flow reorder continuously).
#include <Eigen/Core>

#include <vector>

namespace rbc::mps {

/// One unordered pair i < j closer than the cutoff; r_ij = r_j - r_i (minimum image).
struct NeighbourPair {
  int i = 0;
  int j = 0;
  Eigen::Vector2d r_ij_m = Eigen::Vector2d::Zero();
  double distance_m = 0.0;
};

class NeighbourSearch {
public:
  /// periodic_length_m must be at least 3 cutoffs (three cells across the period, so the
  /// minimum image is unique). InputError otherwise.
  NeighbourSearch(double cutoff_m, double periodic_length_m);

  /// Lists all pairs closer than the cutoff. x need not be wrapped into [0, L).
  void rebuild(const Eigen::Matrix2Xd& position_m);

  [[nodiscard]] const std::vector<NeighbourPair>& pairs() const { return pairs_; }
  [[nodiscard]] double cutoff_m() const { return cutoff_m_; }
  [[nodiscard]] double periodic_length_m() const { return length_m_; }
  /// Shortest periodic image of a separation vector.
  [[nodiscard]] Eigen::Vector2d minimum_image(Eigen::Vector2d d) const;

private:
  double cutoff_m_;
  double length_m_;
  int cells_x_;
  std::vector<NeighbourPair> pairs_;
  std::vector<int> cell_start_;
  std::vector<int> sorted_;
  std::vector<int> cell_of_;
  std::vector<double> sorted_x_;
  std::vector<double> sorted_y_;
};

/// Puts the pairs in lexicographic (i, j) order, the order std::sort by (i, j) gives (no two
/// pairs share both indices), in O(pairs + particles): a counting sort by j, then a stable one
/// by i. The coupled step needs a fixed order (its collision pass is order-dependent); a
/// comparison sort of its pairs took ~9 % of the step's perf samples (2026-12-20). `scratch`
/// keeps its capacity between calls. NumericalError if an index is outside [0, particle_count).
void sort_pairs_by_index(std::vector<NeighbourPair>& pairs, int particle_count, std::vector<NeighbourPair>& scratch);

} // namespace rbc::mps
