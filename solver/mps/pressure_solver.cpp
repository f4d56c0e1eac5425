#include "solver/mps/pressure_solver.hpp"

#include "solver/common/error.hpp"
#include "solver/mps/operators.hpp"
#include "solver/mps/two_level_preconditioner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace rbc::mps {

PressureSolver::PressureSolver(const KernelConstants& pressure_kernel, PressureSolverSettings settings)
    : kernel_(pressure_kernel), settings_(settings), solver_(settings.solver) {
  require_aggregate_bins("pressure", settings.aggregate_length_over_d0, settings.aggregate_height_over_d0);
  rbc::require(settings.density_source_weight >= 0.0 && settings.density_source_weight <= 1.0,
               "pressure: density_source_weight (gamma) must be in [0, 1], got ", settings.density_source_weight);
  rbc::require(settings.relative_compressibility >= 0.0 && settings.relative_compressibility < 1.0,
               "pressure: relative_compressibility must be in [0, 1), got ", settings.relative_compressibility);
  rbc::require(settings.relative_compressibility > 0.0 || settings.solver.method == SpdSolverMethod::jacobi_cg ||
                   settings.solver.uses_aggregates(),
               "pressure: relative_compressibility = 0 (singular matrix) works only with CG methods, not ",
               to_string(settings.solver.method));
}

void PressureSolver::solve(Particles& p, const Eigen::Matrix2Xd& u_star, const std::vector<NeighbourPair>& pairs,
                           double dt_s) {
  rbc::require(dt_s > 0.0, "pressure: time step must be > 0, got ", dt_s);
  const auto t0 = std::chrono::steady_clock::now();
  const int n = p.size();
  std::vector<int> unknown(static_cast<std::size_t>(n), -1);
  std::vector<int> particle;
  particle.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    if (has_pressure(p.type[static_cast<std::size_t>(k)])) {
      unknown[static_cast<std::size_t>(k)] = static_cast<int>(particle.size());
      particle.push_back(k);
    }
  }
  const int m = static_cast<int>(particle.size());
  if (m == 0) {  // nothing carries a pressure (the mean below would read an empty vector)
    p.pressure_Pa.setZero();
    report_ = {};
    assembly_s_ = 0.0;
    return;
  }

  // Matrix: -<lap p> (SPD up to the constants).
  assembler_.reset(m);
  const double lap = kernel_.laplacian_factor();
  for (const auto& pr : pairs) {
    const double w = kernel_.weight(pr.distance_m);
    if (w == 0.0) continue;
    const int ui = unknown[static_cast<std::size_t>(pr.i)];
    const int uj = unknown[static_cast<std::size_t>(pr.j)];
    if (ui < 0 || uj < 0) continue;
    const double a = lap * w;
    assembler_.add_diagonal(ui, a);
    assembler_.add_diagonal(uj, a);
    assembler_.add_pair(ui, uj, -a);
  }
  for (int u = 0; u < m; ++u) assembler_.add_diagonal(u, settings_.relative_compressibility * assembler_.diagonal(u));
  assembler_.build(matrix_);

  // Right-hand side: -(Tanaka-Masunaga source), projected onto zero mean.
  const Eigen::VectorXd div = divergence(u_star, pairs, kernel_);
  Eigen::VectorXd b(m);
  Eigen::VectorXd x(m);
  for (int u = 0; u < m; ++u) {
    const int k = particle[static_cast<std::size_t>(u)];
    const double rho = p.density_kg_m3[k];
    const double source = rho / dt_s * div[k] -
                          settings_.density_source_weight * rho / (dt_s * dt_s) * (p.number_density[k] - kernel_.n0) / kernel_.n0;
    b[u] = -source;
    x[u] = p.pressure_Pa[k];
  }
  b.array() -= b.mean();
  x.array() -= x.mean();
  assembly_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (settings_.solver.uses_aggregates()) {
    std::vector<int> aggregate;
    const int used = spatial_aggregates(p.position_m, particle, settings_.aggregate_length_over_d0 * kernel_.d0_m,
                                        settings_.aggregate_height_over_d0 * kernel_.d0_m, aggregate);
    solver_.set_aggregates(std::move(aggregate), used);
  }
  solver_.set_matrix(matrix_);
  report_ = solver_.solve(b, x);
  x.array() -= x.mean();
  for (int k = 0; k < n; ++k) p.pressure_Pa[k] = 0.0;
  for (int u = 0; u < m; ++u) p.pressure_Pa[particle[static_cast<std::size_t>(u)]] = x[u];
}

Eigen::Matrix2Xd PressureSolver::corrected_velocity(const Particles& p, const Eigen::Matrix2Xd& u_star,
                                                    const std::vector<NeighbourPair>& pairs, double dt_s) const {
  const Eigen::Matrix2Xd grad = pressure_gradient(p.pressure_Pa, p.type, pairs, kernel_);
  Eigen::Matrix2Xd u = u_star;
  for (int k = 0; k < p.size(); ++k)
    if (is_mobile(p.type[static_cast<std::size_t>(k)])) u.col(k) -= dt_s / p.density_kg_m3[k] * grad.col(k);
  return u;
}

} // namespace rbc::mps
