#pragma once
// O(N) cell-list neighbour search, periodic in x (minimum image), unbounded in y. Cells are
// at least one cutoff wide, so every pair closer than the cutoff lies in the same or an
// adjacent cell; a half stencil lists each pair exactly once. Rebuilt every step (the
// particles of a shear flow reorder continuously).
#include <Eigen/Core>

#include <vector>

namespace rbc::mps {

/// One unordered pair i < j closer than the cutoff; r_ij = r_j - r_i (minimum image).
/// The 16-byte-aligned vector comes first so the pair packs into 32 bytes, not 48: every
/// operator streams the pair list once per step.
struct NeighbourPair {
  Eigen::Vector2d r_ij_m = Eigen::Vector2d::Zero();
  double distance_m = 0.0;
  int i = 0;
  int j = 0;
};
static_assert(sizeof(NeighbourPair) == 32, "NeighbourPair should pack into 32 bytes");

class NeighbourSearch {
public:
  /// periodic_length_m must be at least 3 cutoffs (three cells across the period, so the
  /// minimum image is unique). InputError otherwise.
  NeighbourSearch(double cutoff_m, double periodic_length_m);

  /// Also keep the pairs closer than near_cutoff_m (in (0, cutoff]) apart, in the order of
  /// pairs(): the operators on a shorter kernel (pressure r_e = 2.1 d0 beside the viscous 3.1 d0)
  /// then skip the ~55 % of pairs their weight is zero on, with the same sums term for term.
  void set_near_cutoff(double near_cutoff_m);

  /// Lists all pairs closer than the cutoff. x need not be wrapped into [0, L).
  void rebuild(const Eigen::Matrix2Xd& position_m);

  [[nodiscard]] const std::vector<NeighbourPair>& pairs() const { return pairs_; }
  /// The pairs closer than the near cutoff (all pairs if none is set).
  [[nodiscard]] const std::vector<NeighbourPair>& near_pairs() const { return has_near_ ? near_pairs_ : pairs_; }
  [[nodiscard]] double cutoff_m() const { return cutoff_m_; }
  [[nodiscard]] double periodic_length_m() const { return length_m_; }
  /// Shortest periodic image of a separation vector.
  [[nodiscard]] Eigen::Vector2d minimum_image(Eigen::Vector2d d) const;

private:
  void list_pairs(const Eigen::Matrix2Xd& position_m);

  double cutoff_m_;
  double length_m_;
  int cells_x_;
  std::vector<NeighbourPair> pairs_;
  bool has_near_ = false;
  double near_cutoff_m_ = 0.0;
  std::vector<NeighbourPair> near_pairs_;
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
