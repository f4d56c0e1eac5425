#include "solver/rbc/coupled_step.hpp"

#include "solver/common/error.hpp"
#include "solver/membrane/polygon.hpp"
#include "solver/membrane/spring_energy.hpp"
#include "solver/rbc/background_factorisation.hpp"
#include "solver/rbc/block_preconditioner.hpp"
#include "solver/rbc/cell_measurement.hpp"
#include "solver/rbc/cholmod_analysis_lock.hpp"
#include "solver/rbc/implicit_springs.hpp"
#include "solver/rbc/kept_preconditioner.hpp"
#include "solver/mps/implicit_viscous_predictor.hpp"

#include <Eigen/CholmodSupport>
#include <unsupported/Eigen/IterativeSolvers>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace rbc::coupled {

using mps::ParticleType;
using Triplet = Eigen::Triplet<double>;

namespace {
bool mobile(ParticleType t) { return t == ParticleType::fluid || t == ParticleType::membrane; }
bool carries_pressure(ParticleType t) { return t != ParticleType::dummy; }
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// Sums of matrix entries that take a contribution from every pair a particle is in: those that
/// couple the particle's own unknowns (its velocity diagonal, the divergence and gradient entries
/// between its velocity and its pressure, its pressure diagonal). They were half of all triplets.
/// Each sum adds its contributions in the order they come, as Eigen's setFromTriplets adds
/// duplicates, and only a touched entry is emitted: the matrix is bitwise the one the separate
/// triplets gave, with the same pattern (up to the sign of an entry whose contributions cancel to
/// exactly zero, which the flip of the constraint rows made -0 and the negated assembly makes +0).
class OrderedSums {
public:
  explicit OrderedSums(std::size_t n) : value_(n, 0.0), touched_(n, 0) {}
  void add(int k, double v) {
    const auto u = static_cast<std::size_t>(k);
    value_[u] = touched_[u] ? value_[u] + v : v;
    touched_[u] = 1;
  }
  template <typename Emit> void for_each_touched(Emit emit) const {
    for (std::size_t k = 0; k < value_.size(); ++k)
      if (touched_[k]) emit(static_cast<int>(k), value_[k]);
  }

private:
  std::vector<double> value_;
  std::vector<char> touched_;
};
} // namespace

/// CHOLMOD's simplicial LDL^T (no pivoting: the flipped coupled matrix is quasi-definite) with
/// METIS nested-dissection ordering. Measured on the canonical case's matrix (7,707 unknowns,
/// 352k non-zeros), same load for all: Eigen's SimplicialLDLT with AMD factorised in 1,633 ms
/// and solved in 14.9 ms (2.54M non-zeros in L); CHOLMOD with AMD 1,905 / 12.6 ms; with METIS
/// 1,214 / 8.2 ms; with CHOLMOD's own nested dissection 1,168 / 8.8 ms. The solve matters
/// most: GMRES applies it ~20 times per step between refactorisations.
class CoupledStep::Factor : public Eigen::CholmodSimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> {
public:
  Factor() {
    cholmod().nmethods = 1;
    cholmod().method[0].ordering = CHOLMOD_METIS;
  }
};

CoupledStep::~CoupledStep() = default;

CoupledStep::CoupledStep(const CaseParameters& p, const Channel& channel, const MembraneModel& model)
    : p_(p), channel_(channel), model_(model),
      viscous_(mps::KernelConstants::from_square_lattice(p.d0_m, p.re_viscosity_over_d0)),
      pressure_(mps::KernelConstants::from_square_lattice(p.d0_m, p.re_pressure_over_d0)),
      search_(std::max(viscous_.radius_m, pressure_.radius_m), channel.length_m) {
  walls_.bottom_y_m = 0.0;
  walls_.top_y_m = channel.height_m;
  walls_.bottom_velocity_m_s = Eigen::Vector2d(channel.bottom_wall_speed_m_s, 0.0);
  walls_.top_velocity_m_s = Eigen::Vector2d(channel.top_wall_speed_m_s, 0.0);
  if (p.background_refactor_every_steps > 0) background_ = std::make_unique<BackgroundFactorisation>(p, channel, model);
}

bool CoupledStep::starts_factor_life(long step) const {
  return step % (background_ ? p_.background_refactor_every_steps : p_.refactor_every_steps) == 0;
}

FactorSources CoupledStep::factor_sources() const {
  FactorSources out;
  if (background_ && background_->pending_state()) out.pending = *background_->pending_state();
  if (block_source_) out.block = *block_source_;
  if (ldlt_source_) out.ldlt = *ldlt_source_;
  return out;
}

void CoupledStep::restore_factors(const FactorSources& sources, long step) {
  require(!sources.pending || background_ != nullptr,
          "restart: the checkpoint holds a background factorisation, but background_refactor_every_steps is 0");
  if (sources.block) {
    // A step that starts a factor life makes its own block factors: only the source is kept, so
    // that a checkpoint written before any step (nothing left to run) still holds it.
    if (!starts_factor_life(step)) {
      CoupledState work = sources.block->state;
      block_ = factorise_block(flipped_system(work, sources.block->dt_s));
    }
    block_source_ = std::make_unique<FactorSource>(*sources.block);
  }
  if (sources.ldlt) {
    CoupledState work = sources.ldlt->state;
    factorise_ldlt(flipped_system(work, sources.ldlt->dt_s));
    ldlt_source_ = std::make_unique<FactorSource>(*sources.ldlt);
  }
  if (sources.pending) background_->launch(*sources.pending);
}

bool CoupledStep::renew_factors(const CoupledState& s, double dt, StepDiagnostics& d) {
  if (!starts_factor_life(s.step)) return false;
  if (!background_) return true;
  bool taken = false;
  if (background_->pending()) {
    try {
      auto [factors, source] = background_->take();
      block_ = std::move(factors);
      block_source_ = std::make_unique<FactorSource>(std::move(source));
      taken = true;
    } catch (const NumericalError&) {
      d.background_failed = true; // this step factorises its own matrix instead
    }
  }
  background_->launch(background_->predict(s, dt, p_.background_refactor_every_steps));
  return !taken;
}

double CoupledStep::uniform_pressure_eigenvalue() const {
  return block_ ? block_->uniform_pressure_eigenvalue() : 0.0;
}

double CoupledStep::time_step(const CoupledState& s) const {
  double umax = std::abs(p_.wall_speed_m_s);
  for (int i = 0; i < s.particles.size(); ++i)
    if (mobile(s.particles.type[static_cast<std::size_t>(i)])) umax = std::max(umax, s.particles.velocity_m_s.col(i).norm());
  return umax > 0 ? std::min(p_.dt_max_s, p_.courant * p_.d0_m / umax) : p_.dt_max_s;
}

void CoupledStep::find_neighbours(const CoupledState& s) {
  const Eigen::Matrix2Xd& r = s.particles.position_m;
  // A blown-up step can throw particles far off in y; the cell list would then allocate
  // cells across that whole range. Fail with a message instead.
  ensure_numerics(r.allFinite() && (r.row(1).maxCoeff() - r.row(1).minCoeff()) < 1e6 * search_.cutoff_m(),
                  "neighbour search: particle positions non-finite or spread far beyond the channel at step ",
                  s.step);
  search_.rebuild(r);
  pairs_ = search_.pairs();
  for (const auto& q : pairs_)
    ensure_numerics(q.distance_m > 0.0, "particles ", q.i, " and ", q.j, " coincide at step ", s.step);
  // The collision pass updates velocities pair after pair, so its result depends on the
  // pair order: keep one fixed order, independent of the cell layout.
  mps::sort_pairs_by_index(pairs_, s.particles.size(), pair_scratch_);
  // Unknowns: two velocity components per mobile particle, one pressure per non-dummy
  // particle, and the area multiplier.
  const int n = s.particles.size();
  velocity_index_.assign(static_cast<std::size_t>(n), -1);
  pressure_index_.assign(static_cast<std::size_t>(n), -1);
  int next = 0;
  for (int i = 0; i < n; ++i)
    if (mobile(s.particles.type[static_cast<std::size_t>(i)])) velocity_index_[static_cast<std::size_t>(i)] = (next += 2) - 2;
  velocity_rows_ = next;
  for (int i = 0; i < n; ++i)
    if (carries_pressure(s.particles.type[static_cast<std::size_t>(i)])) pressure_index_[static_cast<std::size_t>(i)] = next++;
  // A channel without a cell (the plain-flow verification) has no area row.
  area_index_ = p_.area_constraint && !s.membrane.empty() ? next++ : -1;
  unknowns_ = next;
  first_membrane_ = s.membrane.empty() ? -1 : s.membrane.front();
}

void CoupledStep::compute_number_density(CoupledState& s, StepDiagnostics& d) const {
  auto& n = s.particles.number_density;
  n.setZero();
  for (const auto& q : pairs_) {
    const double w = pressure_.weight(q.distance_m);
    n(q.i) += w;
    n(q.j) += w;
  }
  double sum = 0, worst = 0;
  int count = 0;
  for (int i = 0; i < s.particles.size(); ++i)
    if (s.particles.phase[static_cast<std::size_t>(i)] == mps::Phase::inner) {
      const double dev = (n(i) - pressure_.n0) / pressure_.n0;
      sum += dev;
      worst = std::max(worst, std::abs(dev));
      ++count;
    }
  d.inner_density_mean_deviation = count ? sum / count : 0.0;
  d.inner_density_max_deviation = worst;
}

Eigen::Matrix2Xd CoupledStep::membrane_forces(const CoupledState& s, std::vector<Triplet>& t, double dt) const {
  const Eigen::Matrix2Xd r = s.membrane_positions(channel_.length_m);
  if (s.membrane.empty()) return r;
  membrane::Points gradient = membrane::Points::Zero(2, r.cols());
  membrane::add_gradient(model_.stretch, r, gradient); // Eq. (1)
  membrane::add_gradient(model_.bending, r, gradient); // Eqs. (2)/(5)
  // Implicit springs: F(r + dt u) ~ F - dt H u; in the momentum row (times rho, divided by
  // m/h = rho d0^2) that is (dt/d0^2) H u on the left.
  const int offset = velocity_index_[static_cast<std::size_t>(first_membrane_)];
  const double scale = dt / (p_.d0_m * p_.d0_m);
  if (p_.spring_hessian == "gauss_newton") add_stretch_gauss_newton_hessian(model_.stretch, r, t, offset, scale);
  else membrane::add_psd_hessian(model_.stretch, r, t, offset, scale);
  if (p_.spring_hessian == "gauss_newton") add_bending_gauss_newton_hessian(model_.bending, r, t, offset, scale);
  else membrane::add_psd_hessian(model_.bending, r, t, offset, scale);
  return -gradient; // Eq. (3): F_i = -dW/dr_i
}

std::vector<int> CoupledStep::pressure_reference_particles(const CoupledState& s) const {
  const auto& P = s.particles;
  std::vector<int> reference(static_cast<std::size_t>(P.size()));
  for (int i = 0; i < P.size(); ++i) reference[static_cast<std::size_t>(i)] = i;
  if (p_.pressure_gradient != "difference_min") return reference;
  auto has_pressure = [&](int i) { return pressure_index_[static_cast<std::size_t>(i)] >= 0; };
  for (const auto& q : pairs_) {
    if (pressure_.weight(q.distance_m) <= 0 || P.phase[static_cast<std::size_t>(q.i)] != P.phase[static_cast<std::size_t>(q.j)] ||
        !has_pressure(q.i) || !has_pressure(q.j))
      continue;
    for (auto [a, b] : {std::pair{q.i, q.j}, std::pair{q.j, q.i}}) {
      int& r = reference[static_cast<std::size_t>(a)];
      if (P.pressure_Pa(b) < P.pressure_Pa(r)) r = b;
    }
  }
  return reference;
}

void CoupledStep::assemble(const CoupledState& s, const Eigen::Matrix2Xd& force, std::vector<Triplet>& t,
                           Eigen::VectorXd& rhs, double dt) const {
  const auto& P = s.particles;
  const double rho = p_.density_kg_m3, d0 = p_.d0_m;
  const double c_visc = viscous_.laplacian_factor();  // 2d/(lambda n0)
  const double c_grad = pressure_.gradient_factor();  // d/n0
  const double c_lap = pressure_.laplacian_factor();
  const double tau = p_.stabiliser_tau_over_viscous_time * rho * d0 * d0 / p_.mu_out_Pa_s;
  const bool no_slip_walls = p_.wall_velocity == "no_slip_extrapolated";
  const bool drop_cross_membrane = p_.viscous_pairs_across_membrane == "dropped";
  const double wall_floor_m = mps::ViscousPredictorSettings{}.wall_distance_floor_over_d0 * d0;
  // Which momentum rows take the difference form g (p_j - p_ref(i)) instead of the adjoint's
  // g (p_i + p_j): none, all, or, for "adjoint_membrane_difference", the membrane's only. There the
  // fluid keeps the adjoint's background-pressure repulsion -p c grad(n), which holds its particle
  // spacing, while the membrane feels pressure differences only: the level's push on the
  // membrane's lopsided neighbourhoods (studies findings 12, 13) is gone; finding 14 measures it.
  const bool membrane_rows_only = p_.pressure_gradient == "adjoint_membrane_difference";
  const bool any_difference = p_.pressure_gradient != "adjoint";
  auto difference_row = [&](int i) {
    return any_difference && (!membrane_rows_only || P.type[static_cast<std::size_t>(i)] == ParticleType::membrane);
  };
  rhs.setZero(unknowns_);
  auto vel = [&](int i) { return velocity_index_[static_cast<std::size_t>(i)]; };
  auto prs = [&](int i) { return pressure_index_[static_cast<std::size_t>(i)]; };
  // A particle's own entries, summed apart (OrderedSums): per velocity unknown its diagonal, its
  // divergence entry (own pressure row) and its gradient entry (own pressure column); per pressure
  // unknown its diagonal. The spring Hessian's diagonal entries, already in t, come first in the
  // velocity diagonals' sums, as they came first among the triplets.
  const auto nv = static_cast<std::size_t>(velocity_rows_);
  OrderedSums velocity_diagonal(nv), own_divergence(nv), own_gradient(nv),
      pressure_diagonal(static_cast<std::size_t>(unknowns_ - velocity_rows_));
  t.erase(std::remove_if(t.begin(), t.end(),
                         [&](const Triplet& e) {
                           if (e.row() != e.col()) return false;
                           velocity_diagonal.add(e.row(), e.value());
                           return true;
                         }),
          t.end());
  // Whose pressure a particle's gradient is taken against: its own (difference form), or for
  // "difference_min" the MPS gradient's p^_i = min_j p_j (Koshizuka, Nobe & Oka, IJNMF 26:751, 1998),
  // here over the particle and its same-phase neighbours, chosen by the last step's pressures
  // and then taken implicitly: g (p_j - p_m(i)) pushes i away from every neighbour with a higher
  // pressure, a short-range repulsion that, like the difference form, no uniform pressure feels.
  const std::vector<int> reference = pressure_reference_particles(s);

  // Inertia and the spring force (Eq. 4: h F_i / m_i with m_i = h rho d0^2).
  for (int i = 0; i < P.size(); ++i) {
    if (vel(i) < 0) continue;
    for (int a = 0; a < 2; ++a) {
      velocity_diagonal.add(vel(i) + a, rho / dt);
      rhs(vel(i) + a) += rho * P.velocity_m_s(a, i) / dt;
    }
  }
  for (std::size_t k = 0; k < s.membrane.size(); ++k)
    for (int a = 0; a < 2; ++a)
      rhs(vel(s.membrane[k]) + a) += force(a, static_cast<Eigen::Index>(k)) / (d0 * d0);

  for (const auto& q : pairs_) {
    const int i = q.i, j = q.j;
    // Viscous term, -mu <lap u> with the pairwise harmonic-mean viscosity (continuous shear
    // stress across the plasma / membrane / inner-fluid interfaces).
    const double wv = viscous_.weight(q.distance_m);
    const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
    const bool dropped = drop_cross_membrane && P.type[ui] == mps::ParticleType::fluid &&
                         P.type[uj] == mps::ParticleType::fluid && P.phase[ui] != P.phase[uj];
    if (wv > 0 && (vel(i) >= 0 || vel(j) >= 0) && !dropped) {
      const double mi = P.viscosity_Pa_s(i), mj = P.viscosity_Pa_s(j);
      double a = c_visc * 2 * mi * mj / (mi + mj) * wv;
      if (no_slip_walls && (vel(i) < 0 || vel(j) < 0)) {
        // The wall or dummy particle b takes the velocity that puts no slip on the wall plane,
        // and its mobile partner f's viscosity (the wall has none of its own).
        const int f = vel(i) >= 0 ? i : j, b = vel(i) >= 0 ? j : i;
        a = c_visc * P.viscosity_Pa_s(f) * wv *
            walls_.no_slip_factor(P.position_m(1, f), P.position_m(1, b), wall_floor_m);
      }
      for (int c = 0; c < 2; ++c) {
        if (vel(i) >= 0) {
          velocity_diagonal.add(vel(i) + c, a);
          if (vel(j) >= 0) t.emplace_back(vel(i) + c, vel(j) + c, -a);
          else rhs(vel(i) + c) += a * P.velocity_m_s(c, j);
        }
        if (vel(j) >= 0) {
          velocity_diagonal.add(vel(j) + c, a);
          if (vel(i) >= 0) t.emplace_back(vel(j) + c, vel(i) + c, -a);
          else rhs(vel(j) + c) += a * P.velocity_m_s(c, i);
        }
      }
    }
    const double wp = pressure_.weight(q.distance_m);
    if (wp <= 0) continue;
    // Divergence rows D (both particles' rows hold g.(u_j - u_i)) and the pressure gradient of
    // the momentum rows. The adjoint -D^T puts g (p_i + p_j) in particle i's rows; the difference
    // form g (p_j - p_i) differs only in the sign of a particle's own pressure, and leaves out a
    // partner without pressure (a dummy) instead of counting it at p = 0. The constraint rows are
    // assembled negated (the flipped system of solve()).
    const Eigen::Vector2d g = c_grad * wp / (q.distance_m * q.distance_m) * q.r_ij_m;
    for (int row_particle : {i, j}) {
      const int row = prs(row_particle);
      if (row < 0) continue;
      const int partner = row_particle == i ? j : i;
      for (int c = 0; c < 2; ++c) {
        for (auto [particle, sign] : {std::pair{j, 1.0}, std::pair{i, -1.0}}) {
          const double coeff = sign * g(c);
          if (vel(particle) >= 0) {
            const int column = vel(particle) + c;
            const bool own = particle == row_particle;
            if (own) own_divergence.add(column, -coeff);
            else t.emplace_back(row, column, -coeff);
            if (!difference_row(particle) || !own) {
              if (own) own_gradient.add(column, -coeff);
              else t.emplace_back(column, row, -coeff);
            } else if (prs(partner) >= 0) {
              const int ref = reference[static_cast<std::size_t>(particle)];
              if (ref == particle) own_gradient.add(column, coeff);
              else t.emplace_back(column, prs(ref), coeff);
            }
          } else {
            rhs(row) += coeff * P.velocity_m_s(c, particle);
          }
        }
      }
    }
    // Stabiliser C = -(tau/rho) L_p.
    if (prs(i) >= 0 && prs(j) >= 0) {
      const double a = tau / rho * c_lap * wp;
      pressure_diagonal.add(prs(i) - velocity_rows_, -a);
      pressure_diagonal.add(prs(j) - velocity_rows_, -a);
      t.emplace_back(prs(i), prs(j), a);
      t.emplace_back(prs(j), prs(i), a);
    }
  }
  // Density-drift source, and a compressibility on the diagonal that fixes the pressure level.
  // With the difference gradient the level is felt nowhere. With the adjoint one it is: -D^T of a
  // uniform pressure is not zero wherever the neighbourhoods are not symmetric (membrane, walls),
  // so the level pushes on the cell. It is therefore given in viscous units: the former
  // 1e-6 dt/(rho d0^2) (2.5e-4 mu_out^-1 at Re = 0.2, 2.5e-3 at 0.02) moved phi_LA by 0.05 rad
  // between Re = 0.02 and 0.2 over gamma_t = 4 (now 0.003 rad).
  const double compressibility = p_.pressure_gauge_compressibility / p_.mu_out_Pa_s;
  for (int i = 0; i < P.size(); ++i) {
    if (prs(i) < 0) continue;
    pressure_diagonal.add(prs(i) - velocity_rows_, -compressibility);
    rhs(prs(i)) -= p_.density_source_gamma * (P.number_density(i) - pressure_.n0) / (pressure_.n0 * dt);
  }
  // Enclosed-area row: grad(A).u_membrane = (A0 - A)/dt; its multiplier is the transmural pressure.
  if (area_index_ >= 0) {
    const Eigen::Matrix2Xd r = s.membrane_positions(channel_.length_m);
    const Eigen::Matrix2Xd grad_area = membrane::signed_area_gradient(r);
    const double area = membrane::signed_area(r);
    for (std::size_t k = 0; k < s.membrane.size(); ++k)
      for (int c = 0; c < 2; ++c) {
        const double a = grad_area(c, static_cast<Eigen::Index>(k)) / (d0 * d0);
        t.emplace_back(vel(s.membrane[k]) + c, area_index_, -a);
        t.emplace_back(area_index_, vel(s.membrane[k]) + c, -a);
      }
    rhs(area_index_) = -(s.area0_m2 - area) / (dt * d0 * d0);
    t.emplace_back(area_index_, area_index_, -compressibility * 1e-2); // keeps the system quasi-definite
  }
  // The particles' own entries, each once.
  std::vector<int> own_pressure(nv, -1);
  for (int i = 0; i < P.size(); ++i)
    if (vel(i) >= 0)
      for (int c = 0; c < 2; ++c) own_pressure[static_cast<std::size_t>(vel(i) + c)] = prs(i);
  velocity_diagonal.for_each_touched([&](int k, double v) { t.emplace_back(k, k, v); });
  own_divergence.for_each_touched([&](int k, double v) { t.emplace_back(own_pressure[static_cast<std::size_t>(k)], k, v); });
  own_gradient.for_each_touched([&](int k, double v) { t.emplace_back(k, own_pressure[static_cast<std::size_t>(k)], v); });
  pressure_diagonal.for_each_touched([&](int k, double v) { t.emplace_back(velocity_rows_ + k, velocity_rows_ + k, v); });
}

namespace {
/// Largest accepted relative residual of the coupled solve (the direct solve reaches ~3e-11).
constexpr double max_relative_residual = 1e-6;

double relative_residual(const Eigen::SparseMatrix<double>& m, const Eigen::VectorXd& x, const Eigen::VectorXd& b) {
  return x.allFinite() ? (m * x - b).norm() / std::max(b.norm(), 1e-300) : std::numeric_limits<double>::quiet_NaN();
}

/// Eigen's DGMRES (3.4) hands its Ref-wrapped matrix to a function that takes the matrix type itself,
/// which copies the whole matrix on every solve (~4 % of the canonical step); this passes the matrix.
template <typename Preconditioner>
class RightPreconditionedGmres : public Eigen::DGMRES<Eigen::SparseMatrix<double>, Preconditioner> {
  using Base = Eigen::IterativeSolverBase<Eigen::DGMRES<Eigen::SparseMatrix<double>, Preconditioner>>;

public:
  Eigen::VectorXd solve_from(const Eigen::SparseMatrix<double>& m, const Eigen::VectorXd& b, Eigen::VectorXd x) const {
    this->Base::m_iterations = this->maxIterations(); // as DGMRES::_solve_vector_with_guess_impl
    this->Base::m_error = this->Base::m_tolerance;
    this->dgmres(m, b, x, this->Base::m_preconditioner);
    return x;
  }
};

struct GmresSettings {
  int max_iterations = 150;
  double tolerance = 1e-11;
  bool right_preconditioned = true; ///< coupled_gmres = "right_preconditioned"
};

/// GMRES on the flipped system with a kept preconditioner P; true if it converged and the true
/// residual passes 1e-6.
/// - Right-preconditioned (Eigen's DGMRES with no deflated restarts: GMRES on M P^-1 with modified
///   Gram-Schmidt, Saad, "Iterative Methods for Sparse Linear Systems", SIAM 2003, sec. 9.3.2), from
///   `guess`: its residual is the true one, so it stops at ||b - M x|| <= tol ||b||, and a good guess
///   shortens the solve. Eigen's DGMRES does not count its iterations; they are counted here as
///   applications of P, less the final update's and, from a zero guess, the initial one.
/// - Left-preconditioned (Eigen's GMRES, the archived runs), from zero: it stops on the
///   preconditioned residual, ||P^-1 r|| <= tol ||P^-1 b||. With a stale P the true residual can stay
///   far larger (1.2e-6 near rest, theta0 = 0, k_B = 2e-9 N), hence the second check. A guess would not
///   help it: P^-1 weighs the pressure rows' residual so heavily that the step's initial state, with
///   a true residual of ~1e-2 ||b||, leaves ||P^-1 r|| at 0.1-3 ||P^-1 b|| (canonical case).
template <typename Kept>
bool gmres_converged(const Eigen::SparseMatrix<double>& flipped, const Eigen::VectorXd& b, const Eigen::VectorXd& guess,
                     const Kept* kept, const GmresSettings& g, Eigen::VectorXd& x, StepDiagnostics& d) {
  auto configure = [&](auto& gmres) {
    gmres.preconditioner().kept = kept;
    gmres.setTolerance(g.tolerance);
    gmres.setMaxIterations(g.max_iterations);
    gmres.set_restart(g.max_iterations); // one cycle: no restart
    gmres.compute(flipped);
  };
  Eigen::ComputationInfo info = Eigen::NoConvergence;
  if (g.right_preconditioned) {
    RightPreconditionedGmres<KeptPreconditioner<Kept>> gmres;
    configure(gmres);
    x = gmres.solve_from(flipped, b, guess);
    const long setup_applications = 1 + (guess.squaredNorm() == 0 ? 1 : 0);
    d.iterations += static_cast<int>(std::max(0L, gmres.preconditioner().applications - setup_applications));
    info = gmres.info();
  } else {
    Eigen::GMRES<Eigen::SparseMatrix<double>, KeptPreconditioner<Kept>> gmres;
    configure(gmres);
    x = gmres.solve(b);
    d.iterations += static_cast<int>(gmres.iterations());
    info = gmres.info();
  }
  if (info != Eigen::Success || !x.allFinite()) return false;
  d.residual = relative_residual(flipped, x, b);
  return d.residual < max_relative_residual;
}
} // namespace

void CoupledStep::solve(const Eigen::SparseMatrix<double>& flipped, const Eigen::VectorXd& b,
                        const Eigen::VectorXd& guess, Eigen::VectorXd& x, StepDiagnostics& d, bool refactor_step) {
  // The constraint rows come negated from assemble(): with the adjoint gradient the system is then symmetric and
  // quasi-definite (A SPD, the negated stabiliser + compressibility block negative definite, the
  // area row with a tiny negative diagonal). The difference gradient flips the sign of the entries
  // that couple a particle's velocity to its own pressure, so its system is not symmetric. Both
  // routes keep their factors for `refactor_every_steps` steps, because factorising is the
  // expensive part and the particles move little per step; refactoring on fixed step numbers keeps
  // a restart bitwise identical (renew_factors).
  const auto t0 = std::chrono::steady_clock::now();
  // The block route falls back to the LDL^T one if even a fresh block factor does not converge.
  const bool solved =
      p_.coupled_preconditioner == "block_triangular" && solve_block_triangular(flipped, b, guess, x, d, refactor_step);
  if (!solved) solve_ldlt(flipped, b, guess, x, d, refactor_step);
  ensure_numerics(x.allFinite() && d.residual < max_relative_residual, "coupled solve: relative residual ", d.residual);
  d.solve_ms = ms_since(t0);
}

bool CoupledStep::solve_block_triangular(const Eigen::SparseMatrix<double>& flipped, const Eigen::VectorXd& b,
                                         const Eigen::VectorXd& guess, Eigen::VectorXd& x, StepDiagnostics& d,
                                         bool refactor_step) {
  // GMRES with the block-triangular preconditioner of block_preconditioner.hpp: ~17 iterations
  // with a fresh factor, ~37 at an age of 9 steps (canonical case, deflated, a random right-hand
  // side), 25 a step on average right-preconditioned from the step's state; a refactorisation
  // (velocity block + Schur approximation) costs ~45 ms, a tenth of the LDL^T's.
  const GmresSettings g{150, p_.coupled_gmres_tolerance, p_.coupled_gmres == "right_preconditioned"};
  if (block_ && block_->rows() == unknowns_ && !refactor_step && gmres_converged(flipped, b, guess, block_.get(), g, x, d))
    return true;
  block_ = factorise_block(flipped);
  block_source_ = std::make_unique<FactorSource>(FactorSource{*solving_state_, solving_dt_s_});
  ++d.factorisations;
  return gmres_converged(flipped, b, guess, block_.get(), g, x, d);
}

std::unique_ptr<BlockTriangularPreconditioner> CoupledStep::factorise_block(const Eigen::SparseMatrix<double>& flipped) const {
  auto block = std::make_unique<BlockTriangularPreconditioner>();
  const int particle_pressures = (area_index_ >= 0 ? area_index_ : unknowns_) - velocity_rows_;
  block->compute(flipped, velocity_rows_, p_.schur_beta, p_.deflate_uniform_pressure ? particle_pressures : 0,
                 p_.block_factor_ordering == "amd" ? FactorOrdering::amd : FactorOrdering::metis,
                 p_.block_velocity_factor == "scalar" ? VelocityFactorKind::scalar : VelocityFactorKind::vector);
  return block;
}

void CoupledStep::factorise_ldlt(const Eigen::SparseMatrix<double>& flipped) {
  auto factor = std::make_unique<Factor>();
  // Eigen's CholmodBase does not check cholmod_analyze's result: check CHOLMOD's status after
  // each phase, so a failed ordering is an error message, not a null dereference.
  {
    const std::lock_guard<std::mutex> lock(cholmod_analysis_mutex());
    factor->analyzePattern(flipped);
  }
  ensure_numerics(factor->cholmod().status == CHOLMOD_OK, "coupled solve: CHOLMOD analysis failed (status ",
                  factor->cholmod().status, ") at ", unknowns_, " unknowns");
  factor->factorize(flipped);
  ensure_numerics(factor->cholmod().status == CHOLMOD_OK && factor->info() == Eigen::Success,
                  "coupled solve: sparse LDL^T factorisation failed (CHOLMOD status ", factor->cholmod().status,
                  ") at ", unknowns_, " unknowns");
  factor_ = std::move(factor); // only a factor that succeeded replaces the kept one and its source
}

void CoupledStep::solve_ldlt(const Eigen::SparseMatrix<double>& flipped, const Eigen::VectorXd& b,
                             const Eigen::VectorXd& guess, Eigen::VectorXd& x, StepDiagnostics& d, bool refactor_step) {
  // Sparse LDL^T without pivoting: a quasi-definite matrix has one for every symmetric ordering
  // (Vanderbei, SIAM J. Optim. 5:100, 1995). Between refactorisations GMRES solves the current
  // system with the kept factor as preconditioner (~18 iterations), and refactors if it fails.
  const bool right = p_.coupled_gmres == "right_preconditioned";
  if (factor_ && factor_->rows() == unknowns_ && !refactor_step &&
      gmres_converged(flipped, b, guess, factor_.get(), GmresSettings{40, p_.coupled_gmres_tolerance, right}, x, d))
    return;
  factorise_ldlt(flipped);
  ldlt_source_ = std::make_unique<FactorSource>(FactorSource{*solving_state_, solving_dt_s_});
  ++d.factorisations;
  // With the difference gradient the matrix is not symmetric and the factor (of its lower
  // triangle: the adjoint system) only preconditions it.
  if (p_.pressure_gradient == "adjoint") {
    x = factor_->solve(b);
    d.residual = relative_residual(flipped, x, b);
  } else if (!gmres_converged(flipped, b, guess, factor_.get(), GmresSettings{150, p_.coupled_gmres_tolerance, right},
                              x, d)) {
    d.residual = relative_residual(flipped, x, b);
  }
}

Eigen::VectorXd CoupledStep::initial_guess(const CoupledState& s) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(unknowns_);
  if (p_.coupled_gmres != "right_preconditioned") return x; // left-preconditioned GMRES starts from zero
  const auto& P = s.particles;
  for (int i = 0; i < P.size(); ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (velocity_index_[u] >= 0) x.segment<2>(velocity_index_[u]) = P.velocity_m_s.col(i);
    if (pressure_index_[u] >= 0) x(pressure_index_[u]) = P.pressure_Pa(i);
  }
  if (area_index_ >= 0) x(area_index_) = s.transmural_pressure_Pa;
  return x;
}

int CoupledStep::apply_collisions(CoupledState& s) const {
  // Koshizuka-type collision model: pairs closer than c d0 that approach each other lose
  // (1 + e)/2 of their approach velocity each (equal masses). Membrane particles count as
  // walls here: only the fluid partner's velocity changes, so the membrane velocities stay
  // those of the coupled solve and the enclosed-area row it satisfied still holds (a symmetric
  // collision moved membrane particles after the solve and cost up to 0.17 % of area per
  // run in tests). Membrane-membrane pairs are left to the springs.
  if (p_.collision_distance_over_d0 <= 0) return 0;
  auto& P = s.particles;
  const double limit = p_.collision_distance_over_d0 * p_.d0_m, e = p_.collision_restitution;
  auto fluid = [&](int i) { return P.type[static_cast<std::size_t>(i)] == ParticleType::fluid; };
  int count = 0;
  for (const auto& q : pairs_) {
    if (q.distance_m >= limit) continue;
    const bool fi = fluid(q.i), fj = fluid(q.j);
    if (!fi && !fj) continue;
    const Eigen::Vector2d n = q.r_ij_m / q.distance_m;
    const double approach = (P.velocity_m_s.col(q.j) - P.velocity_m_s.col(q.i)).dot(n);
    if (approach >= 0) continue;
    ++count;
    if (fi && fj) {
      const double dv = 0.5 * (1 + e) * approach;
      P.velocity_m_s.col(q.i) += dv * n;
      P.velocity_m_s.col(q.j) -= dv * n;
    } else if (fi) {
      P.velocity_m_s.col(q.i) += (1 + e) * approach * n;
    } else {
      P.velocity_m_s.col(q.j) -= (1 + e) * approach * n;
    }
  }
  return count;
}

double CoupledStep::shift_fluid_particles(CoupledState& s, ShiftingStrength strength, bool sees_membrane) const {
  // delta r_i = -beta d0 sum_j (w_ij/n0) r_ij/|r_ij|, capped; on the pairs of this step with
  // separations advanced by the step's velocities. Membrane and walls are not shifted.
  if (strength.beta <= 0) return 0.0;
  auto& P = s.particles;
  Eigen::Matrix2Xd shift = Eigen::Matrix2Xd::Zero(2, P.size());
  for (const auto& q : pairs_) {
    const double w = pressure_.weight(q.distance_m);
    if (w <= 0) continue;
    if (!sees_membrane && (P.type[static_cast<std::size_t>(q.i)] == ParticleType::membrane ||
                                       P.type[static_cast<std::size_t>(q.j)] == ParticleType::membrane))
      continue;
    const Eigen::Vector2d e = q.r_ij_m / q.distance_m;
    shift.col(q.i) -= w / pressure_.n0 * e;
    shift.col(q.j) += w / pressure_.n0 * e;
  }
  const double cap = strength.cap_m;
  double largest = 0.0;
  for (int i = 0; i < P.size(); ++i) {
    if (P.type[static_cast<std::size_t>(i)] != ParticleType::fluid) continue;
    Eigen::Vector2d dr = strength.beta * p_.d0_m * shift.col(i);
    if (dr.norm() > cap) dr *= cap / dr.norm();
    P.position_m.col(i) += dr;
    largest = std::max(largest, dr.norm());
  }
  return largest;
}

void CoupledStep::wrap_periodic(CoupledState& s) const {
  auto& x = s.particles.position_m;
  for (int i = 0; i < s.particles.size(); ++i) {
    x(0, i) = std::fmod(x(0, i), channel_.length_m);
    if (x(0, i) < 0) x(0, i) += channel_.length_m;
  }
}

double CoupledStep::min_fluid_pair_distance(const CoupledState& s) const {
  double m = 1e300;
  for (const auto& q : pairs_)
    if (s.particles.type[static_cast<std::size_t>(q.i)] == ParticleType::fluid ||
        s.particles.type[static_cast<std::size_t>(q.j)] == ParticleType::fluid)
      m = std::min(m, q.distance_m);
  return m;
}

std::string PackingReport::text() const {
  std::ostringstream os;
  os << "initial packing: " << iterations << " sweeps; inner-fluid max |n - n0|/n0 " << inner_max_deviation_before
     << " -> " << inner_max_deviation_after << " (mean " << inner_mean_deviation_after
     << "), closest pair with a fluid particle " << min_pair_distance_before_m << " -> " << min_pair_distance_after_m
     << " m, largest shift in the last sweep " << largest_last_shift_m << " m, "
     << refused_moves << " shifts refused at the membrane or a wall";
  return os.str();
}

PackingReport CoupledStep::pack(CoupledState& s, long iterations) {
  require(!s.membrane.empty(), "initial packing needs a cell: it keeps each phase on its side of the membrane");
  PackingReport r;
  const ShiftingStrength packing = packing_shifting_strength(p_);
  r.iterations = packing.beta > 0 ? iterations : 0; // the sweeps are shifting sweeps
  StepDiagnostics d;
  find_neighbours(s);
  compute_number_density(s, d);
  r.inner_max_deviation_before = d.inner_density_max_deviation;
  r.min_pair_distance_before_m = min_fluid_pair_distance(s);
  const Eigen::Matrix2Xd cell = s.membrane_positions(channel_.length_m);
  const Eigen::Vector2d centre = membrane::centroid(cell);
  auto& P = s.particles;
  for (long k = 0; k < r.iterations; ++k) {
    const Eigen::Matrix2Xd before = P.position_m;
    // Packing always counts the membrane: without it the sweeps pile fluid onto the membrane.
    r.largest_last_shift_m = shift_fluid_particles(s, packing, true);
    for (int i = 0; i < P.size(); ++i) {
      if (P.type[static_cast<std::size_t>(i)] != ParticleType::fluid) continue;
      const Eigen::Vector2d x = P.position_m.col(i);
      const bool inner = P.phase[static_cast<std::size_t>(i)] == mps::Phase::inner;
      if (inside_periodic_cell(cell, centre, channel_.length_m, x) != inner || x.y() < 0 ||
          x.y() > channel_.height_m) {
        P.position_m.col(i) = before.col(i);
        ++r.refused_moves;
      }
    }
    wrap_periodic(s);
    find_neighbours(s);
  }
  compute_number_density(s, d);
  r.inner_max_deviation_after = d.inner_density_max_deviation;
  r.inner_mean_deviation_after = d.inner_density_mean_deviation;
  r.min_pair_distance_after_m = min_fluid_pair_distance(s);
  return r;
}

Eigen::SparseMatrix<double> CoupledStep::flipped_system(CoupledState& s, double dt) {
  StepDiagnostics d;
  find_neighbours(s);
  compute_number_density(s, d);
  std::vector<Triplet> triplets;
  const Eigen::Matrix2Xd force = membrane_forces(s, triplets, dt);
  Eigen::VectorXd rhs;
  assemble(s, force, triplets, rhs, dt);
  Eigen::SparseMatrix<double> m(unknowns_, unknowns_);
  m.setFromTriplets(triplets.begin(), triplets.end());
  return m;
}

StepDiagnostics CoupledStep::advance(CoupledState& s, double dt) {
  const auto t0 = std::chrono::steady_clock::now();
  StepDiagnostics d;
  d.dt_s = dt;
  auto& P = s.particles;

  const bool refactor_step = renew_factors(s, dt, d);
  find_neighbours(s);
  compute_number_density(s, d);
  // Kept between steps: a fresh buffer every step cost its page faults (perf). A pair gives at most 14
  // triplets since the own entries are summed apart; those sums and the spring Hessian add a few per particle.
  triplets_.clear();
  triplets_.reserve(pairs_.size() * 16);
  const Eigen::Matrix2Xd force = membrane_forces(s, triplets_, dt);
  Eigen::VectorXd rhs;
  assemble(s, force, triplets_, rhs, dt);
  Eigen::SparseMatrix<double> m(unknowns_, unknowns_);
  m.setFromTriplets(triplets_.begin(), triplets_.end());
  Eigen::VectorXd x;
  // The factorisations of this solve record this state as their source (for checkpoints); its
  // positions and velocities are still those of the step's start.
  solving_state_ = &s;
  solving_dt_s_ = dt;
  struct Forget { const CoupledState*& state; ~Forget() { state = nullptr; } } forget{solving_state_};
  solve(m, rhs, initial_guess(s), x, d, refactor_step);

  // Correction: the solved velocity, pressure and transmural pressure.
  for (int i = 0; i < P.size(); ++i) {
    if (velocity_index_[static_cast<std::size_t>(i)] >= 0)
      P.velocity_m_s.col(i) = x.segment<2>(velocity_index_[static_cast<std::size_t>(i)]);
    if (pressure_index_[static_cast<std::size_t>(i)] >= 0) P.pressure_Pa(i) = x(pressure_index_[static_cast<std::size_t>(i)]);
  }
  s.transmural_pressure_Pa = area_index_ >= 0 ? x(area_index_) : 0.0;
  d.transmural_pressure_Pa = s.transmural_pressure_Pa;

  d.collisions = apply_collisions(s);
  for (int i = 0; i < P.size(); ++i)
    if (velocity_index_[static_cast<std::size_t>(i)] >= 0) P.position_m.col(i) += dt * P.velocity_m_s.col(i);
  // Shifting uses this step's pairs with separations advanced by the step.
  for (auto& q : pairs_) {
    q.r_ij_m += dt * (P.velocity_m_s.col(q.j) - P.velocity_m_s.col(q.i));
    q.distance_m = q.r_ij_m.norm();
  }
  shift_fluid_particles(s, shifting_strength(p_, dt), p_.shifting_sees_membrane);
  wrap_periodic(s);
  d.min_pair_distance_m = 1e300;
  for (const auto& q : pairs_) {
    d.min_pair_distance_m = std::min(d.min_pair_distance_m, q.distance_m);
    if (q.distance_m < 0.6 * p_.d0_m) ++d.pairs_closer_than_0_6_d0;
  }
  d.max_speed_m_s = 0;
  for (int i = 0; i < P.size(); ++i) d.max_speed_m_s = std::max(d.max_speed_m_s, P.velocity_m_s.col(i).norm());
  ensure_numerics(P.position_m.allFinite() && P.velocity_m_s.allFinite(), "non-finite position or velocity at step ",
                  s.step);
  s.time_s += dt;
  ++s.step;
  d.step_ms = ms_since(t0);
  return d;
}

} // namespace rbc::coupled
