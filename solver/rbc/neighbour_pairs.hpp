#pragma once
// Pairs of particles closer than a cutoff, periodic in x (minimum image), by a cell list.
// (solver/mps has its own NeighbourSearch; this one stays here so the coupled model builds on
// its own while that library is being written — to be replaced by it.)
#include <Eigen/Core>

#include <vector>

namespace rbc::coupled {

struct Pair {
  int i;
  int j;
  Eigen::Vector2d r_ij_m; ///< r_j - r_i, minimum image
  double distance_m;
};

/// Every unordered pair i < j with |r_ij| < cutoff_m, in a deterministic order.
std::vector<Pair> find_pairs(const Eigen::Matrix2Xd& position_m, double cutoff_m, double period_m);

} // namespace rbc::coupled
