#include "solver/mps/particle_regularisation.hpp"

#include "solver/common/error.hpp"

namespace rbc::mps {

CollisionModel::CollisionModel(double d0_m, CollisionSettings s)
    : distance_m_(s.distance_over_d0 * d0_m), restitution_(s.restitution) {
  rbc::require(s.distance_over_d0 > 0.0 && s.distance_over_d0 < 1.0, "collision: distance_over_d0 must be in (0, 1), got ",
               s.distance_over_d0);
  rbc::require(s.restitution >= 0.0 && s.restitution <= 1.0, "collision: restitution must be in [0, 1], got ", s.restitution);
}

int CollisionModel::apply(Particles& p, const std::vector<NeighbourPair>& pairs) const {
  int count = 0;
  for (const auto& pr : pairs) {
    if (pr.distance_m >= distance_m_ || pr.distance_m <= 0.0) continue;
    const bool mi = is_mobile(p.type[static_cast<std::size_t>(pr.i)]);
    const bool mj = is_mobile(p.type[static_cast<std::size_t>(pr.j)]);
    if (!mi && !mj) continue;
    const Eigen::Vector2d e = pr.r_ij_m / pr.distance_m;
    const double approach = (p.velocity_m_s.col(pr.i) - p.velocity_m_s.col(pr.j)).dot(e);
    if (approach <= 0.0) continue;
    ++count;
    // Boundary particles have infinite mass; mobile ones their own mass (rho d0^2 per depth).
    const double mass_i = mi ? p.density_kg_m3[pr.i] : 0.0;
    const double mass_j = mj ? p.density_kg_m3[pr.j] : 0.0;
    const double impulse = (1.0 + restitution_) * approach;
    if (mi && mj) {
      const double total = mass_i + mass_j;
      p.velocity_m_s.col(pr.i) -= impulse * mass_j / total * e;
      p.velocity_m_s.col(pr.j) += impulse * mass_i / total * e;
    } else if (mi) {
      p.velocity_m_s.col(pr.i) -= impulse * e;
    } else {
      p.velocity_m_s.col(pr.j) += impulse * e;
    }
  }
  return count;
}

ParticleShifting::ParticleShifting(const KernelConstants& kernel, double d0_m, ShiftingSettings s)
    : kernel_(kernel), d0_m_(d0_m), settings_(s) {
  rbc::require(s.beta >= 0.0 && s.beta <= 1.0, "shifting: beta must be in [0, 1], got ", s.beta);
  rbc::require(s.cap_over_d0 > 0.0 && s.cap_over_d0 <= 0.5, "shifting: cap_over_d0 must be in (0, 0.5], got ", s.cap_over_d0);
}

double ParticleShifting::apply(Particles& p, const std::vector<NeighbourPair>& pairs) const {
  Eigen::Matrix2Xd shift = Eigen::Matrix2Xd::Zero(2, p.size());
  for (const auto& pr : pairs) {
    const double w = kernel_.weight(pr.distance_m);
    if (w == 0.0) continue;
    const Eigen::Vector2d e = pr.r_ij_m * (w / (kernel_.n0 * pr.distance_m));
    shift.col(pr.i) -= e;
    shift.col(pr.j) += e;
  }
  const double cap = settings_.cap_over_d0 * d0_m_;
  double largest = 0.0;
  for (int k = 0; k < p.size(); ++k) {
    if (!is_mobile(p.type[static_cast<std::size_t>(k)])) continue;
    Eigen::Vector2d d = settings_.beta * d0_m_ * shift.col(k);
    const double len = d.norm();
    if (len > cap) d *= cap / len;
    p.position_m.col(k) += d;
    largest = std::max(largest, std::min(len, cap));
  }
  return largest;
}

} // namespace rbc::mps
