#include "solver/mps/implicit_viscous_predictor.hpp"

#include "solver/common/error.hpp"
#include "solver/mps/operators.hpp"
#include "solver/mps/paired_component_operator.hpp"
#include "solver/mps/two_level_preconditioner.hpp"

#include <algorithm>
#include <chrono>

namespace rbc::mps {

ImplicitViscousPredictor::ImplicitViscousPredictor(const KernelConstants& viscosity_kernel, const ChannelWalls& walls,
                                                   double d0_m, ViscousPredictorSettings settings)
    : kernel_(viscosity_kernel), walls_(walls), d0_m_(d0_m), settings_(settings), solver_(settings.solver) {
  rbc::require(settings.wall_distance_floor_over_d0 > 0.0 && settings.wall_distance_floor_over_d0 <= 0.5,
               "viscous predictor: wall_distance_floor_over_d0 must be in (0, 0.5], got ",
               settings.wall_distance_floor_over_d0);
  require_aggregate_bins("viscous predictor", settings.aggregate_length_over_d0, settings.aggregate_height_over_d0);
}

void ImplicitViscousPredictor::assemble(const Particles& p, const std::vector<NeighbourPair>& pairs, double dt_s) {
  rbc::require(dt_s > 0.0, "viscous predictor: time step must be > 0, got ", dt_s);
  const auto t0 = std::chrono::steady_clock::now();
  dt_s_ = dt_s;
  const int n = p.size();
  unknown_.assign(static_cast<std::size_t>(n), -1);
  particle_of_unknown_.clear();
  for (int k = 0; k < n; ++k) {
    if (is_mobile(p.type[static_cast<std::size_t>(k)])) {
      unknown_[static_cast<std::size_t>(k)] = static_cast<int>(particle_of_unknown_.size());
      particle_of_unknown_.push_back(k);
    }
  }
  const int m = unknown_count();
  assembler_.reset(m);
  wall_rhs_ = Eigen::Matrix2Xd::Zero(2, m);
  for (int u = 0; u < m; ++u) {
    const int k = particle_of_unknown_[static_cast<std::size_t>(u)];
    assembler_.add_diagonal(u, p.density_kg_m3[k] / dt_s);
  }
  const double factor = kernel_.laplacian_factor();
  const double floor = settings_.wall_distance_floor_over_d0 * d0_m_;
  for (const auto& pr : pairs) {
    const double w = kernel_.weight(pr.distance_m);
    if (w == 0.0) continue;
    const int ui = unknown_[static_cast<std::size_t>(pr.i)];
    const int uj = unknown_[static_cast<std::size_t>(pr.j)];
    if (ui >= 0 && uj >= 0) {
      const double a = factor * pair_viscosity(p.viscosity_Pa_s[pr.i], p.viscosity_Pa_s[pr.j]) * w;
      assembler_.add_diagonal(ui, a);
      assembler_.add_diagonal(uj, a);
      assembler_.add_pair(ui, uj, -a);
    } else if (ui >= 0 || uj >= 0) {
      // Mobile particle f next to boundary particle b: no-slip extrapolation (Morris et al.).
      const int f = ui >= 0 ? pr.i : pr.j;
      const int b = ui >= 0 ? pr.j : pr.i;
      const int uf = ui >= 0 ? ui : uj;
      const double yb = p.position_m(1, b);
      const double beta = walls_.no_slip_factor(p.position_m(1, f), yb, floor);
      const double a = factor * p.viscosity_Pa_s[f] * w * beta;
      assembler_.add_diagonal(uf, a);
      wall_rhs_.col(uf) += a * walls_.velocity_near(yb);
    }
  }
  assembler_.build(matrix_);
  coupled_entries_.clear();
  report_ = {};
  report_.assembly_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void ImplicitViscousPredictor::add_coupled_block(const std::vector<Eigen::Triplet<double>>& entries) {
  const int limit = 2 * unknown_count();
  for (const auto& e : entries) {
    rbc::ensure_numerics(e.row() >= 0 && e.row() < limit && e.col() >= 0 && e.col() < limit,
                         "viscous predictor: coupled block entry (", e.row(), ", ", e.col(), ") outside 2 x ",
                         unknown_count(), " unknowns");
  }
  coupled_entries_.insert(coupled_entries_.end(), entries.begin(), entries.end());
}

Eigen::Matrix2Xd ImplicitViscousPredictor::solve(const Particles& p, const Eigen::Matrix2Xd& force_density_N_m3) {
  rbc::ensure_numerics(dt_s_ > 0.0, "viscous predictor: solve() before assemble()");
  rbc::require(force_density_N_m3.cols() == p.size(), "viscous predictor: force density has ", force_density_N_m3.cols(),
               " columns for ", p.size(), " particles");
  const int m = unknown_count();
  Eigen::Matrix2Xd rhs = wall_rhs_;
  Eigen::Matrix2Xd guess(2, m);
  Eigen::Matrix2Xd old_velocity(2, m);
  for (int u = 0; u < m; ++u) {
    const int k = particle_of_unknown_[static_cast<std::size_t>(u)];
    old_velocity.col(u) = p.velocity_m_s.col(k);
    rhs.col(u) += p.density_kg_m3[k] / dt_s_ * p.velocity_m_s.col(k) + force_density_N_m3.col(k);
    guess.col(u) = p.velocity_m_s.col(k);
    // Warm start: u^k plus the previous step's predictor increment (in a steady flow the
    // predictor undoes the same viscous/pressure imbalance every step).
    if (last_increment_.cols() == p.size()) guess.col(u) += last_increment_.col(k);
  }
  Eigen::Matrix2Xd solution(2, m);
  if (coupled_entries_.empty()) {
    report_.coupled = false;
    if (settings_.solver.uses_aggregates()) {
      std::vector<int> aggregate;
      const int used = spatial_aggregates(p.position_m, particle_of_unknown_,
                                          settings_.aggregate_length_over_d0 * kernel_.d0_m,
                                          settings_.aggregate_height_over_d0 * kernel_.d0_m, aggregate);
      solver_.set_aggregates(std::move(aggregate), used);
    }
    solver_.set_matrix(matrix_);
    // Tolerance reference: the residual of u^k, i.e. the force imbalance the step has to
    // remove, over both components together. Relative to ||b|| instead (dominated by
    // rho/dt u^k) the error per step would be a fixed fraction of |u| however small the
    // step's change, and it accumulates as a lag over many short steps.
    Eigen::Matrix2Xd residual_of_old = rhs;
    Eigen::Map<Eigen::VectorXd> residual(residual_of_old.data(), 2 * m);
    PairedComponentOperator(matrix_).add_product(residual, Eigen::Map<const Eigen::VectorXd>(old_velocity.data(), 2 * m), -1.0);
    const double reference = std::max(residual_of_old.norm(), 1e-12 * rhs.norm());
    report_.components_together = settings_.solve_components_together;
    if (settings_.solve_components_together) {
      solution = guess;
      report_.component[0] = solver_.solve_paired(rhs, solution, reference);
    } else {
      for (int c = 0; c < 2; ++c) {
        Eigen::VectorXd b = rhs.row(c).transpose();
        Eigen::VectorXd x = guess.row(c).transpose();
        report_.component[c] = solver_.solve(b, x, reference);
        solution.row(c) = x.transpose();
      }
    }
  } else {
    report_.coupled = true;
    std::vector<Eigen::Triplet<double>> t = coupled_entries_;
    t.reserve(t.size() + 2 * static_cast<std::size_t>(matrix_.nonZeros()));
    for (int r = 0; r < m; ++r)
      for (SymmetricCsrMatrix::InnerIterator it(matrix_, r); it; ++it)
        for (int c = 0; c < 2; ++c) t.emplace_back(2 * r + c, 2 * static_cast<int>(it.col()) + c, it.value());
    SparseMatrixRM big(2 * m, 2 * m);
    big.setFromTriplets(t.begin(), t.end());
    if (settings_.solver.uses_aggregates()) {
      // One coarse unknown per aggregate and component (x of unknown u at 2u, y at 2u+1).
      std::vector<int> aggregate;
      const int used = spatial_aggregates(p.position_m, particle_of_unknown_,
                                          settings_.aggregate_length_over_d0 * kernel_.d0_m,
                                          settings_.aggregate_height_over_d0 * kernel_.d0_m, aggregate);
      std::vector<int> interleaved(2 * static_cast<std::size_t>(m));
      for (int u = 0; u < m; ++u)
        for (int c = 0; c < 2; ++c) interleaved[2 * static_cast<std::size_t>(u) + c] = 2 * aggregate[static_cast<std::size_t>(u)] + c;
      solver_.set_aggregates(std::move(interleaved), 2 * used);
    }
    solver_.set_matrix(big);
    Eigen::VectorXd b = Eigen::Map<const Eigen::VectorXd>(rhs.data(), 2 * m);
    Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(guess.data(), 2 * m);
    report_.component[0] = solver_.solve(b, x);
    solution = Eigen::Map<const Eigen::Matrix2Xd>(x.data(), 2, m);
  }
  Eigen::Matrix2Xd u_star = p.velocity_m_s;
  for (int u = 0; u < m; ++u) u_star.col(particle_of_unknown_[static_cast<std::size_t>(u)]) = solution.col(u);
  if (settings_.extrapolate_warm_start) last_increment_ = u_star - p.velocity_m_s;
  return u_star;
}

} // namespace rbc::mps
