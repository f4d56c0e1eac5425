#pragma once
// Two remedies against particle clustering and voids, applied after the pressure correction.
// Both act on mobile particles only; walls and dummies keep their lattice.
#include "solver/mps/kernel.hpp"
#include "solver/mps/neighbour_search.hpp"
#include "solver/mps/particles.hpp"

#include <Eigen/Core>

#include <vector>

namespace rbc::mps {

/// Collision model of the MPS practice (Koshizuka's group, e.g. Lee et al., Comput. Methods
/// Appl. Mech. Eng. 200:1113, 2011): a pair closer than `distance_over_d0` d0 that is
/// approaching exchanges momentum along the line of centres with restitution coefficient e
/// (e = 1 elastic: the approach velocity is reversed; e = 0: it is removed).
struct CollisionSettings {
  double distance_over_d0 = 0.8;
  double restitution = 0.2;
};

class CollisionModel {
public:
  CollisionModel(double d0_m, CollisionSettings settings);
  /// Modifies velocities in place; returns the number of colliding pairs.
  int apply(Particles& particles, const std::vector<NeighbourPair>& pairs) const;

private:
  double distance_m_;
  double restitution_;
};

/// Particle shifting (Xu, Stansby & Laurence, JCP 228:6703, 2009; Lind et al., JCP 231:1499,
/// 2012), in the number-density form of the notes:
///   delta r_i = -beta d0 sum_j (w_ij / n0) r_ij / |r_ij|,  |delta r_i| <= cap d0,
/// i.e. each fluid particle is moved a little away from its crowded side. Velocities are not
/// interpolated (the shift is a fraction of d0 in a smooth low-Re flow).
struct ShiftingSettings {
  double beta = 0.1;
  double cap_over_d0 = 0.05;
};

class ParticleShifting {
public:
  ParticleShifting(const KernelConstants& kernel, double d0_m, ShiftingSettings settings);
  /// Returns the largest shift applied [m]. Mobile particles only; boundary pairs count.
  double apply(Particles& particles, const std::vector<NeighbourPair>& pairs) const;

private:
  KernelConstants kernel_;
  double d0_m_;
  ShiftingSettings settings_;
};

} // namespace rbc::mps
