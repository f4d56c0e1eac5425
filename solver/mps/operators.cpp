#include "solver/mps/operators.hpp"

#include <algorithm>

namespace rbc::mps {

Eigen::VectorXd number_density(int n_particles, const std::vector<NeighbourPair>& pairs,
                               const KernelConstants& kernel) {
  Eigen::VectorXd n = Eigen::VectorXd::Zero(n_particles);
  for (const auto& p : pairs) {
    const double w = kernel.weight(p.distance_m);
    n[p.i] += w;
    n[p.j] += w;
  }
  return n;
}

Eigen::VectorXd laplacian(const Eigen::VectorXd& phi, const std::vector<NeighbourPair>& pairs,
                          const KernelConstants& kernel) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(phi.size());
  for (const auto& p : pairs) {
    const double w = kernel.weight(p.distance_m);
    const double flux = w * (phi[p.j] - phi[p.i]);
    out[p.i] += flux;
    out[p.j] -= flux;
  }
  return kernel.laplacian_factor() * out;
}

Eigen::Matrix2Xd pressure_gradient(const Eigen::VectorXd& phi, const std::vector<ParticleType>& type,
                                   const std::vector<NeighbourPair>& pairs, const KernelConstants& kernel) {
  const int n = static_cast<int>(phi.size());
  Eigen::VectorXd phi_hat = phi;
  for (const auto& p : pairs) {
    if (p.distance_m >= kernel.radius_m) continue;
    if (!has_pressure(type[static_cast<std::size_t>(p.i)]) || !has_pressure(type[static_cast<std::size_t>(p.j)])) continue;
    phi_hat[p.i] = std::min(phi_hat[p.i], phi[p.j]);
    phi_hat[p.j] = std::min(phi_hat[p.j], phi[p.i]);
  }
  Eigen::Matrix2Xd g = Eigen::Matrix2Xd::Zero(2, n);
  for (const auto& p : pairs) {
    const double w = kernel.weight(p.distance_m);
    if (w == 0.0) continue;
    if (!has_pressure(type[static_cast<std::size_t>(p.i)]) || !has_pressure(type[static_cast<std::size_t>(p.j)])) continue;
    const Eigen::Vector2d e = p.r_ij_m * (w / (p.distance_m * p.distance_m));
    g.col(p.i) += (phi[p.j] - phi_hat[p.i]) * e;
    g.col(p.j) -= (phi[p.i] - phi_hat[p.j]) * e;  // r_ji = -r_ij
  }
  return kernel.gradient_factor() * g;
}

Eigen::Matrix2Xd gradient(const Eigen::VectorXd& phi, const std::vector<NeighbourPair>& pairs,
                          const KernelConstants& kernel) {
  Eigen::Matrix2Xd g = Eigen::Matrix2Xd::Zero(2, phi.size());
  for (const auto& p : pairs) {
    const double w = kernel.weight(p.distance_m);
    if (w == 0.0) continue;
    const Eigen::Vector2d e = p.r_ij_m * ((phi[p.j] - phi[p.i]) * w / (p.distance_m * p.distance_m));
    g.col(p.i) += e;
    g.col(p.j) += e;  // (phi_i - phi_j)(-r_ij) = the same vector
  }
  return kernel.gradient_factor() * g;
}

Eigen::VectorXd divergence(const Eigen::Matrix2Xd& u, const std::vector<NeighbourPair>& pairs,
                           const KernelConstants& kernel) {
  Eigen::VectorXd div = Eigen::VectorXd::Zero(u.cols());
  for (const auto& p : pairs) {
    const double w = kernel.weight(p.distance_m);
    if (w == 0.0) continue;
    const double term = (u.col(p.j) - u.col(p.i)).dot(p.r_ij_m) * w / (p.distance_m * p.distance_m);
    div[p.i] += term;
    div[p.j] += term;
  }
  return kernel.gradient_factor() * div;
}

} // namespace rbc::mps
