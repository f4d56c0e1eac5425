#pragma once
// The MPS particle-interaction models (Koshizuka & Oka, Nucl. Sci. Eng. 123:421, 1996), with
// r_ij = r_j - r_i and w_ij = w(|r_ij|) for the kernel passed in. Each acts on a pair list
// from NeighbourSearch whose cutoff is at least the kernel radius (pairs beyond r_e have
// w = 0 and drop out, so one search at the largest radius serves every kernel).
#include "solver/mps/kernel.hpp"
#include "solver/mps/neighbour_search.hpp"
#include "solver/mps/particles.hpp"

#include <Eigen/Core>

#include <vector>

namespace rbc::mps {

/// n_i = sum_{j != i} w_ij over all particles (fluid, membrane, wall, dummy).
[[nodiscard]] Eigen::VectorXd number_density(int n_particles, const std::vector<NeighbourPair>& pairs,
                                             const KernelConstants& kernel);

/// Laplacian model <lap phi>_i = 2d/(lambda n0) sum_j (phi_j - phi_i) w_ij over all pairs.
[[nodiscard]] Eigen::VectorXd laplacian(const Eigen::VectorXd& phi, const std::vector<NeighbourPair>& pairs,
                                        const KernelConstants& kernel);

/// Gradient model of Koshizuka, Nobe & Oka (IJNMF 26:751, 1998):
/// <grad phi>_i = d/n0 sum_j (phi_j - phi_hat_i) r_ij w_ij / |r_ij|^2, phi_hat_i = min(phi_i,
/// min_j phi_j). Subtracting the local minimum makes every term push particles apart, which
/// is what stops pressure-driven clustering. Only particles with has_pressure(type) take part
/// (dummy layers carry no pressure); the result is computed for every particle.
[[nodiscard]] Eigen::Matrix2Xd pressure_gradient(const Eigen::VectorXd& phi, const std::vector<ParticleType>& type,
                                                 const std::vector<NeighbourPair>& pairs,
                                                 const KernelConstants& kernel);

/// Plain MPS gradient d/n0 sum_j (phi_j - phi_i) r_ij w_ij / |r_ij|^2 over all pairs (no
/// minimum subtraction): first-order consistent on a lattice; for diagnostics and tests.
[[nodiscard]] Eigen::Matrix2Xd gradient(const Eigen::VectorXd& phi, const std::vector<NeighbourPair>& pairs,
                                        const KernelConstants& kernel);

/// Divergence model <div u>_i = d/n0 sum_j (u_j - u_i) . r_ij w_ij / |r_ij|^2 over all pairs.
[[nodiscard]] Eigen::VectorXd divergence(const Eigen::Matrix2Xd& u, const std::vector<NeighbourPair>& pairs,
                                         const KernelConstants& kernel);

/// Pairwise viscosity of two particles: the harmonic mean 2 mu_i mu_j / (mu_i + mu_j). It is
/// symmetric in i, j, so the viscous operator stays symmetric, and for a pair straddling an
/// interface it is the series (stress-continuous) combination of the two viscosities.
[[nodiscard]] inline double pair_viscosity(double mu_i, double mu_j) {
  return 2.0 * mu_i * mu_j / (mu_i + mu_j);
}

} // namespace rbc::mps
