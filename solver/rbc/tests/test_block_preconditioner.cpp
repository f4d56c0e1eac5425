// The coupled system's matrix and its block-triangular preconditioner (block_preconditioner.hpp):
// the two pressure gradients act on a uniform pressure as documented, the preconditioner's
// solve() inverts P = [A B^T; 0 -S^] exactly, GMRES with it reaches the direct solution of a real
// coupled system, the right-preconditioned GMRES of the step stops on the true residual, and bad
// input is an error, not a crash; the velocity block factorised for x and y at once solves as the
// whole-block factor does.
#include "solver/common/error.hpp"
#include "solver/rbc/block_preconditioner.hpp"
#include "solver/rbc/cell_placement.hpp"
#include "solver/rbc/coupled_step.hpp"
#include "solver/rbc/kept_preconditioner.hpp"
#include "solver/rbc/tests/ellipse_cell.hpp"

#include <Eigen/Geometry>
#include <Eigen/SparseLU>
#include <gtest/gtest.h>
#include <unsupported/Eigen/IterativeSolvers>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace rbc::coupled;
using Sparse = Eigen::SparseMatrix<double>;

namespace {
/// A 3.8 x 1.3 um ellipse of 48 membrane particles (its turning angles as natural state) placed
/// in the channel of `p` and packed, with the step that packed it.
struct PackedEllipse {
  explicit PackedEllipse(const CaseParameters& p)
      : shape(test_cells::ellipse_shape()), state(place_cell(p, make_channel(p), shape, report)),
        step(p, make_channel(p), make_membrane_model(p, shape)) {
    step.pack(state, 50);
  }
  rbc::membrane::ShapeFile shape;
  PlacementReport report;
  CoupledState state;
  CoupledStep step;
};

/// The flipped coupled matrix of a 3.8 x 1.3 um ellipse in the canonical case after packing,
/// and its number of velocity rows; `last_pressure_Pa_per_m`, if not zero, gives the particles a
/// last-step pressure growing along it (what "difference_min" chooses its references by);
/// `membrane_rows`, if given, receives which velocity rows belong to membrane particles, and
/// `row_phases` the phase of each velocity row's particle (solid for the membrane).
std::pair<Sparse, int> coupled_system(const CaseParameters& p = {},
                                      const Eigen::Vector2d& last_pressure_Pa_per_m = Eigen::Vector2d::Zero(),
                                      std::vector<bool>* membrane_rows = nullptr,
                                      std::vector<rbc::mps::Phase>* row_phases = nullptr) {
  PackedEllipse e(p);
  CoupledState& s = e.state;
  CoupledStep& step = e.step;
  s.particles.pressure_Pa = s.particles.position_m.transpose() * last_pressure_Pa_per_m;
  Sparse m = step.flipped_system(s, step.time_step(s));
  int velocity_rows = 0;
  for (int i = 0; i < s.particles.size(); ++i) {
    const auto t = s.particles.type[static_cast<std::size_t>(i)];
    if (!rbc::mps::is_mobile(t)) continue;
    velocity_rows += 2;
    if (membrane_rows) membrane_rows->insert(membrane_rows->end(), 2, t == rbc::mps::ParticleType::membrane);
    if (row_phases) row_phases->insert(row_phases->end(), 2, s.particles.phase[static_cast<std::size_t>(i)]);
  }
  return {m, velocity_rows};
}

/// The momentum rows' force from a uniform pressure of 1 Pa (the gradient block times ones, the
/// area multiplier's column left out), largest over the rows, relative to the largest row of |G|.
double uniform_pressure_force(const std::string& gradient) {
  CaseParameters p;
  p.pressure_gradient = gradient;
  const auto [m, nv] = coupled_system(p, Eigen::Vector2d(1e6, 3e5)); // 1 Pa/um, as a cell's Laplace jump over its size
  const Eigen::Index np = m.rows() - nv - 1; // the last unknown is the area multiplier
  const Sparse g = m.block(0, nv, nv, np);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(np);
  return (g * ones).cwiseAbs().maxCoeff() / (g.cwiseAbs() * ones).maxCoeff();
}
} // namespace

TEST(CoupledSystem, OnlyTheAdjointGradientFeelsAUniformPressure) {
  // Koshizuka & Oka's difference form g (p_j - p_i) cancels a uniform pressure in every row;
  // the adjoint -D^T, g (p_i + p_j), does not where a neighbourhood is lopsided (membrane,
  // walls). That is why the pressure level matters with the adjoint (studies finding 12).
  const double difference = uniform_pressure_force("difference"), adjoint = uniform_pressure_force("adjoint");
  const double lowest = uniform_pressure_force("difference_min");
  std::printf("largest |G 1| / largest |G| 1: difference %.2e, difference_min %.2e, adjoint %.2e\n", difference,
              lowest, adjoint);
  EXPECT_LT(difference, 1e-12);
  EXPECT_LT(lowest, 1e-12);
  EXPECT_GT(adjoint, 0.1);
}

TEST(CoupledSystem, DifferenceMinChangesOnlyTheGradientBlock) {
  // With a pressure that grew along x at the last step, "difference_min" moves each fluid
  // particle's own-pressure entries to the column of its lowest same-phase neighbour (p^_i of
  // Koshizuka, Nobe & Oka 1998), so its gradient block differs from the difference form's, and only there:
  // the divergence rows and the velocity block are the same. (Which neighbour each row picks is
  // not checked here, only that the choice moves the gradient block and nothing else.)
  CaseParameters p;
  p.pressure_gradient = "difference";
  const Eigen::Vector2d slope(1e6, 0.0);
  const auto [plain, nv] = coupled_system(p, slope);
  p.pressure_gradient = "difference_min";
  const auto [lowest, nv_min] = coupled_system(p, slope);
  ASSERT_EQ(nv, nv_min);
  const Eigen::Index np = plain.rows() - nv;
  EXPECT_EQ((Sparse(plain.topLeftCorner(nv, nv)) - Sparse(lowest.topLeftCorner(nv, nv))).norm(), 0.0);
  EXPECT_EQ((Sparse(plain.bottomRows(np)) - Sparse(lowest.bottomRows(np))).norm(), 0.0);
  const Sparse g_plain = plain.topRightCorner(nv, np), g_min = lowest.topRightCorner(nv, np);
  EXPECT_GT((g_plain - g_min).norm(), 0.1 * g_plain.norm());
}

TEST(CoupledSystem, AdjointMembraneDifferenceTakesTheDifferenceFormInMembraneRowsOnly) {
  // "adjoint_membrane_difference": the membrane's momentum rows are the difference form's, every
  // other row and block the adjoint's. So a uniform pressure pushes the fluid (the adjoint's
  // repulsion next to the membrane and walls) and exerts no force on the membrane.
  CaseParameters p;
  p.pressure_gradient = "adjoint";
  std::vector<bool> membrane;
  const auto [adjoint, nv] = coupled_system(p, Eigen::Vector2d::Zero(), &membrane);
  p.pressure_gradient = "difference";
  const Sparse difference = coupled_system(p).first;
  p.pressure_gradient = "adjoint_membrane_difference";
  const Sparse mixed = coupled_system(p).first;
  ASSERT_EQ(static_cast<int>(membrane.size()), nv);
  ASSERT_GT(std::count(membrane.begin(), membrane.end(), true), 0);
  const Eigen::Index np = adjoint.rows() - nv;
  Eigen::VectorXd is_membrane(nv);
  for (int k = 0; k < nv; ++k) is_membrane(k) = membrane[static_cast<std::size_t>(k)] ? 1.0 : 0.0;
  const Sparse pick_membrane = Sparse(is_membrane.asDiagonal());
  const Sparse pick_fluid = Sparse((Eigen::VectorXd::Ones(nv) - is_membrane).asDiagonal());
  auto gradient = [&](const Sparse& m) { return Sparse(m.topRightCorner(nv, np)); };
  EXPECT_EQ((Sparse(pick_membrane * gradient(mixed)) - Sparse(pick_membrane * gradient(difference))).norm(), 0.0);
  EXPECT_EQ((Sparse(pick_fluid * gradient(mixed)) - Sparse(pick_fluid * gradient(adjoint))).norm(), 0.0);
  EXPECT_EQ((Sparse(mixed.topLeftCorner(nv, nv)) - Sparse(adjoint.topLeftCorner(nv, nv))).norm(), 0.0);
  EXPECT_EQ((Sparse(mixed.bottomRows(np)) - Sparse(adjoint.bottomRows(np))).norm(), 0.0);
  // A uniform 1 Pa (the area multiplier's column left out): no force on any membrane row.
  const Sparse g = gradient(mixed).leftCols(np - 1);
  const Eigen::VectorXd force = g * Eigen::VectorXd::Ones(np - 1);
  const double scale = (g.cwiseAbs() * Eigen::VectorXd::Ones(np - 1)).maxCoeff();
  const double on_membrane = force.cwiseProduct(is_membrane).cwiseAbs().maxCoeff() / scale;
  const double on_fluid = force.cwiseProduct(Eigen::VectorXd::Ones(nv) - is_membrane).cwiseAbs().maxCoeff() / scale;
  std::printf("uniform pressure, adjoint_membrane_difference: largest |G 1| / |G| 1 on membrane rows %.2e, "
              "on fluid rows %.2e\n", on_membrane, on_fluid);
  EXPECT_LT(on_membrane, 1e-12);
  // Non-zero, far above round-off (measured 0.045: the adjoint's 0.374 of the test above sits on
  // membrane rows, where the neighbourhoods are most lopsided).
  EXPECT_GT(on_fluid, 1e-3);
}

TEST(CoupledSystem, DroppedCrossMembranePairsLeaveThePlasmaAndInnerFluidCoupledOnlyThroughTheMembrane) {
  // viscous_pairs_across_membrane = "dropped" removes the viscous pairs between a plasma and an
  // inner-fluid particle, and only those: each pair's off-diagonal entries go, and its diagonal
  // share with them (so every row sum of the velocity block stays), while every other entry, the
  // membrane's couplings to both fluids and the pressure and divergence blocks are untouched.
  using rbc::mps::Phase;
  const auto is_cross = [](Phase a, Phase b) { return a != b && a != Phase::solid && b != Phase::solid; };
  CaseParameters p;
  std::vector<Phase> phase, phase_dropped;
  const auto [kept, nv] = coupled_system(p, Eigen::Vector2d::Zero(), nullptr, &phase);
  p.viscous_pairs_across_membrane = "dropped";
  const auto [dropped, nv_dropped] = coupled_system(p, Eigen::Vector2d::Zero(), nullptr, &phase_dropped);
  ASSERT_EQ(nv, nv_dropped);
  ASSERT_EQ(phase, phase_dropped);
  const Sparse a_kept = kept.topLeftCorner(nv, nv), a_dropped = dropped.topLeftCorner(nv, nv);
  int cross_kept = 0, cross_dropped = 0, other_changed = 0;
  for (Eigen::Index col = 0; col < nv; ++col) {
    for (Sparse::InnerIterator it(a_kept, col); it; ++it) {
      const Phase pr = phase[static_cast<std::size_t>(it.row())], pc = phase[static_cast<std::size_t>(col)];
      if (is_cross(pr, pc)) {
        cross_kept += it.value() != 0;
      } else if (it.row() != col && a_dropped.coeff(it.row(), col) != it.value()) {
        ++other_changed;
      }
    }
    for (Sparse::InnerIterator it(a_dropped, col); it; ++it)
      cross_dropped += it.value() != 0 && is_cross(phase[static_cast<std::size_t>(it.row())],
                                                   phase[static_cast<std::size_t>(col)]);
  }
  std::printf("plasma-inner entries of the velocity block: kept %d, dropped %d\n", cross_kept, cross_dropped);
  EXPECT_GT(cross_kept, 100); // the 3.1 d0 stencil reaches through the thin ellipse
  EXPECT_EQ(cross_dropped, 0);
  EXPECT_EQ(other_changed, 0);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(nv);
  EXPECT_LT(((a_kept - a_dropped) * ones).cwiseAbs().maxCoeff(), 1e-12 * a_kept.cwiseAbs().sum() / nv);
  EXPECT_GT((a_kept - a_dropped).norm(), 0.0);
  EXPECT_LT((a_dropped - Sparse(a_dropped.transpose())).norm(), 1e-12 * a_dropped.norm());
  for (std::size_t k = 0; k < phase.size(); ++k) {
    if (phase[k] == Phase::solid) {
      const auto r = static_cast<Eigen::Index>(k);
      EXPECT_EQ(a_dropped.coeff(r, r), a_kept.coeff(r, r)) << "membrane row " << r;
    }
  }
  const Eigen::Index rows = kept.rows();
  EXPECT_EQ((kept.rightCols(rows - nv) - dropped.rightCols(rows - nv)).norm(), 0.0);
  EXPECT_EQ((kept.bottomRows(rows - nv) - dropped.bottomRows(rows - nv)).norm(), 0.0);
}

TEST(BlockTriangularPreconditioner, SolveInvertsTheBlockTriangle) {
  const auto [m, nv] = coupled_system();
  const Eigen::Index np = m.rows() - nv;
  constexpr double beta = 3.0;
  BlockTriangularPreconditioner pre;
  pre.compute(m, nv, beta);
  // P built here from its definition, independently of the class.
  const Sparse a = m.topLeftCorner(nv, nv), bt = m.topRightCorner(nv, np);
  Sparse s_hat = -Sparse(m.bottomRightCorner(np, np));
  const Eigen::VectorXd lumped = Sparse(bt.transpose() * a.diagonal().cwiseInverse().asDiagonal() * bt).diagonal();
  for (Eigen::Index k = 0; k < np; ++k) s_hat.coeffRef(k, k) += beta * lumped(k);
  const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(m.rows(), -1.0, 2.0).array().sin();
  Eigen::VectorXd pv(m.rows());
  pv.head(nv) = a * v.head(nv) + bt * v.tail(np);
  pv.tail(np) = -(s_hat * v.tail(np));
  EXPECT_LT((pre.solve(pv) - v).norm(), 1e-9 * v.norm());
}

TEST(BlockTriangularPreconditioner, DeflationCorrectsTheUniformPressureModeOnly) {
  // With v the normalised uniform pressure (area multiplier left out), the deflated S' must carry
  // the true Schur complement's v^T S v, i.e. lambda = v^T S v / v^T S^ v with S v computed here
  // independently (SparseLU of A), and solve() must invert P' = [A B^T; 0 -S'] with
  // S' = S^ + (lambda - 1) S^ v v^T S^ / (v^T S^ v), built here from that definition.
  const auto [m, nv] = coupled_system();
  const Eigen::Index np = m.rows() - nv, uniform = np - 1; // the last unknown is the area multiplier
  constexpr double beta = 3.0;
  BlockTriangularPreconditioner pre;
  pre.compute(m, nv, beta, static_cast<int>(uniform), FactorOrdering::amd);
  const Sparse a = m.topLeftCorner(nv, nv), bt = m.topRightCorner(nv, np), b = m.bottomLeftCorner(np, nv);
  const Sparse c = -Sparse(m.bottomRightCorner(np, np));
  Sparse s_hat = c;
  const Eigen::VectorXd lumped = Sparse(bt.transpose() * a.diagonal().cwiseInverse().asDiagonal() * bt).diagonal();
  for (Eigen::Index k = 0; k < np; ++k) s_hat.coeffRef(k, k) += beta * lumped(k);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(np);
  v.head(uniform).setOnes();
  v.normalize();
  Eigen::SparseLU<Sparse> lu_a(a);
  ASSERT_EQ(lu_a.info(), Eigen::Success);
  const Eigen::VectorXd sv = c * v + b * Eigen::VectorXd(lu_a.solve(Eigen::VectorXd(bt * v)));
  const Eigen::VectorXd hv = s_hat * v;
  const double lambda = v.dot(sv) / v.dot(hv);
  std::printf("uniform pressure mode: v^T S v / v^T S^ v = %.3e (class: %.3e)\n", lambda,
              pre.uniform_pressure_eigenvalue());
  EXPECT_NEAR(pre.uniform_pressure_eigenvalue(), lambda, 1e-8 * lambda);
  EXPECT_LT(lambda, 0.1); // the lumped S^ overcharges a uniform pressure (~0.003 on the biconcave cell)
  auto s_prime = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    return s_hat * x + (lambda - 1) * hv * (hv.dot(x) / v.dot(hv));
  };
  EXPECT_NEAR(v.dot(s_prime(v)), v.dot(sv), 1e-8 * v.dot(sv));
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(m.rows(), -1.0, 2.0).array().sin();
  Eigen::VectorXd px(m.rows());
  px.head(nv) = a * x.head(nv) + bt * x.tail(np);
  px.tail(np) = -s_prime(x.tail(np));
  EXPECT_LT((pre.solve(px) - x).norm(), 1e-9 * x.norm());
  // The area multiplier is outside the mode: deflating every pressure row would differ.
  BlockTriangularPreconditioner all_rows;
  all_rows.compute(m, nv, beta, static_cast<int>(np), FactorOrdering::amd);
  EXPECT_GT((all_rows.solve(px) - x).norm(), 1e-6 * x.norm());
}

TEST(BlockTriangularPreconditioner, GmresReachesTheDirectSolution) {
  // Both pressure gradients: the difference form's system is not symmetric, which GMRES and the
  // block-upper-triangular P (built from the matrix's own blocks) do not need. With the archived
  // runs' preconditioner (METIS, no deflation), and with AMD without and with deflation, so that
  // the deflation's effect on the iterations is measured at one ordering.
  struct Variant {
    const char* name;
    bool deflated;
    FactorOrdering ordering;
  };
  const Variant variants[] = {{"METIS (archived)", false, FactorOrdering::metis},
                              {"AMD", false, FactorOrdering::amd},
                              {"AMD, deflated (default)", true, FactorOrdering::amd}};
  for (const std::string gradient : {"adjoint", "difference"}) {
    CaseParameters p;
    p.pressure_gradient = gradient;
    const auto [m, nv] = coupled_system(p);
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(m.rows(), 0.0, 5.0).array().cos();
    Eigen::SparseLU<Sparse> lu(m);
    ASSERT_EQ(lu.info(), Eigen::Success);
    const Eigen::VectorXd direct = lu.solve(b);
    std::vector<long> iterations;
    for (const Variant& variant : variants) {
      BlockTriangularPreconditioner pre;
      pre.compute(m, nv, 3.0, variant.deflated ? static_cast<int>(m.rows() - nv - 1) : 0, variant.ordering);
      Eigen::GMRES<Sparse, KeptPreconditioner<BlockTriangularPreconditioner>> gmres;
      gmres.preconditioner().kept = &pre;
      gmres.setTolerance(1e-11);
      gmres.setMaxIterations(150);
      gmres.set_restart(150);
      gmres.compute(m);
      const Eigen::VectorXd x = gmres.solve(b);
      ASSERT_EQ(gmres.info(), Eigen::Success) << gradient << ", " << variant.name;
      iterations.push_back(static_cast<long>(gmres.iterations()));
      std::printf("block-triangular GMRES, %s gradient, %s: %ld iterations, |x - x_direct|/|x_direct| = %.2e\n",
                  gradient.c_str(), variant.name, iterations.back(), (x - direct).norm() / direct.norm());
      EXPECT_LT(gmres.iterations(), 40) << gradient; // 22 with a fresh factor on the biconcave cell (BENCHMARKS.md)
      EXPECT_LT((x - direct).norm(), 1e-8 * direct.norm()) << gradient << ", " << variant.name;
    }
    EXPECT_LT(iterations[2], iterations[1]) << gradient; // adjoint 23 -> 17 on the biconcave cell
  }
}

TEST(BlockTriangularPreconditioner, RightPreconditionedGmresStopsOnTheTrueResidual) {
  // Over one kept factor's life (refactor_every_steps = 10, steps 0-11), the same state advanced
  // with each coupled_gmres variant: the right-preconditioned one (the default, from the step's
  // initial state) must leave a true residual at its tolerance (the rounding between its Arnoldi
  // estimate and the recomputed residual is allowed 1.5x), which the left-preconditioned one
  // (from zero, stopping on ||P^-1 r||) does not promise; and it must need fewer iterations
  // (canonical biconcave cell, 200 steps: 25.2 against 28.8 a step). Both solve the same system:
  // their first step's velocities agree to the solves' accuracy.
  struct Run {
    std::vector<double> residuals;
    long iterations = 0;
    Eigen::Matrix2Xd first_velocities;
  };
  auto run = [](const std::string& variant) {
    CaseParameters p;
    p.coupled_gmres = variant;
    PackedEllipse e(p);
    Run r;
    for (int k = 0; k < 12; ++k) {
      const StepDiagnostics d = e.step.advance(e.state, e.step.time_step(e.state));
      r.residuals.push_back(d.residual);
      r.iterations += d.iterations;
      if (k == 0) r.first_velocities = e.state.particles.velocity_m_s;
    }
    return r;
  };
  const Run right = run("right_preconditioned"), left = run("left_preconditioned");
  const double tolerance = CaseParameters{}.coupled_gmres_tolerance;
  const double right_worst = *std::max_element(right.residuals.begin(), right.residuals.end());
  const double left_worst = *std::max_element(left.residuals.begin(), left.residuals.end());
  std::printf("12 steps: right-preconditioned %ld GMRES iterations, largest true residual %.2e; "
              "left-preconditioned %ld, %.2e\n", right.iterations, right_worst, left.iterations, left_worst);
  EXPECT_LE(right_worst, 1.5 * tolerance);
  EXPECT_GT(left_worst, right_worst); // this case tells the two stops apart (9.8e-10 against 9.0e-12)
  EXPECT_LT(right.iterations, left.iterations);
  EXPECT_GT(right.iterations, left.iterations / 2); // counted from DGMRES's preconditioner applications (not lost)
  const double speed = right.first_velocities.norm();
  EXPECT_LT((right.first_velocities - left.first_velocities).norm(), 1e-8 * speed);
}

TEST(BlockTriangularPreconditioner, CoupledStepDeflatesTheParticlePressuresWithoutTheAreaRow) {
  // The step hands the preconditioner the number of particle-pressure rows: every pressure unknown
  // but the area multiplier. Its lambda must be that of exactly those rows.
  const CaseParameters p;
  PackedEllipse e(p);
  CoupledState& s = e.state;
  CoupledStep& step = e.step;
  const double dt = step.time_step(s);
  const Sparse m = step.flipped_system(s, dt);
  int nv = 0;
  for (int i = 0; i < s.particles.size(); ++i)
    if (rbc::mps::is_mobile(s.particles.type[static_cast<std::size_t>(i)])) nv += 2;
  const int pressures = static_cast<int>(m.rows()) - nv;
  EXPECT_EQ(step.uniform_pressure_eigenvalue(), 0.0); // no factorisation yet
  step.advance(s, dt); // step 0 factorises, on the matrix of this state and dt
  auto lambda = [&](int rows) {
    BlockTriangularPreconditioner pre;
    pre.compute(m, nv, p.schur_beta, rows, FactorOrdering::amd);
    return pre.uniform_pressure_eigenvalue();
  };
  const double expected = lambda(pressures - 1);
  std::printf("uniform pressure mode of the step: lambda %.6e (with the area row %.3e)\n",
              step.uniform_pressure_eigenvalue(), lambda(pressures));
  EXPECT_NEAR(step.uniform_pressure_eigenvalue(), expected, 1e-12 * expected);
  EXPECT_GT(std::abs(lambda(pressures) - expected), 1e-6 * expected);
  EXPECT_GT(std::abs(lambda(pressures - 2) - expected), 1e-6 * expected);
}

TEST(BlockTriangularPreconditioner, RefusesAVelocityBlockThatDoesNotFit) {
  const auto [m, nv] = coupled_system();
  BlockTriangularPreconditioner pre;
  EXPECT_THROW(pre.compute(m, 0, 3.0), rbc::NumericalError);
  EXPECT_THROW(pre.compute(m, static_cast<int>(m.rows()), 3.0), rbc::NumericalError);
  // A velocity block that is not positive definite (its sign flipped) is reported, not used.
  Sparse flipped = -m;
  EXPECT_THROW(pre.compute(flipped, nv, 3.0), rbc::NumericalError);
}

// ---- The velocity block's two factorisations (velocity_block_factor.hpp). ----
namespace {
/// An SPD matrix with two unknowns per particle: a shifted 1-D Laplacian over `particles`, the
/// same for x and y, plus `xy` coupling x and y of every `coupled_every`-th particle (0: none).
Sparse scalar_times_identity(int particles, double xy = 0.0, int coupled_every = 0) {
  std::vector<Eigen::Triplet<double>> t;
  for (int k = 0; k < particles; ++k)
    for (int c = 0; c < 2; ++c) {
      t.emplace_back(2 * k + c, 2 * k + c, 2.5);
      if (k + 1 < particles) {
        t.emplace_back(2 * k + c, 2 * (k + 1) + c, -1.0);
        t.emplace_back(2 * (k + 1) + c, 2 * k + c, -1.0);
      }
    }
  if (coupled_every > 0)
    for (int k = 0; k < particles; k += coupled_every) {
      t.emplace_back(2 * k, 2 * k + 1, xy);
      t.emplace_back(2 * k + 1, 2 * k, xy);
    }
  Sparse a(2 * particles, 2 * particles);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

double relative_residual_of(const VelocityBlockFactor& f, const Sparse& a, const Eigen::VectorXd& r) {
  return (a * f.solve(r) - r).norm() / r.norm();
}
} // namespace

TEST(VelocityBlockFactor, ScalarSolvesTheCoupledVelocityBlockAsTheVectorFactorDoes) {
  std::vector<bool> membrane_rows;
  const auto [m, nv] = coupled_system({}, Eigen::Vector2d::Zero(), &membrane_rows);
  const Sparse a = m.topLeftCorner(nv, nv);
  const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(nv, -3.0, 5.0).array().cos();
  VelocityBlockFactor vector, scalar;
  vector.compute(a, VelocityFactorKind::vector, FactorOrdering::amd);
  scalar.compute(a, VelocityFactorKind::scalar, FactorOrdering::amd);
  // The coupled set is the membrane: its spring Hessian is what couples x and y.
  const auto membrane_particles = std::count(membrane_rows.begin(), membrane_rows.end(), true) / 2;
  EXPECT_EQ(vector.coupled_particles(), -1);
  EXPECT_EQ(scalar.coupled_particles(), membrane_particles);
  EXPECT_GT(membrane_particles, 0);
  // Roundoff of either: the vector factor's own residual is ~2e-12 on this block.
  const double vector_residual = relative_residual_of(vector, a, r);
  EXPECT_LT(vector_residual, 1e-10);
  EXPECT_LT(relative_residual_of(scalar, a, r), 2 * vector_residual);
  EXPECT_LT((scalar.solve(r) - vector.solve(r)).norm(), 1e-11 * vector.solve(r).norm());
}

TEST(VelocityBlockFactor, BlockPreconditionerGivesTheSameSolveWithEither) {
  const auto [m, nv] = coupled_system();
  const auto uniform_rows = static_cast<int>(m.rows() - nv - 1); // the last unknown is the area multiplier
  BlockTriangularPreconditioner vector, scalar;
  vector.compute(m, nv, 3.0, uniform_rows, FactorOrdering::amd, VelocityFactorKind::vector);
  scalar.compute(m, nv, 3.0, uniform_rows, FactorOrdering::amd, VelocityFactorKind::scalar);
  const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(m.rows(), 1.0, -2.0).array().sin();
  EXPECT_LT((scalar.solve(r) - vector.solve(r)).norm(), 1e-11 * vector.solve(r).norm());
  EXPECT_NEAR(scalar.uniform_pressure_eigenvalue(), vector.uniform_pressure_eigenvalue(),
              1e-10 * vector.uniform_pressure_eigenvalue());
}

TEST(VelocityBlockFactor, WithoutXyCouplingNoParticleIsLeftToTheSchurComplement) {
  const Sparse a = scalar_times_identity(300);
  VelocityBlockFactor f;
  f.compute(a, VelocityFactorKind::scalar, FactorOrdering::amd);
  EXPECT_EQ(f.coupled_particles(), 0);
  EXPECT_LT(relative_residual_of(f, a, Eigen::VectorXd::LinSpaced(600, 0.0, 1.0)), 1e-13);
}

TEST(VelocityBlockFactor, ComponentsThatDifferAreCoupledToo) {
  // y differs from x on one particle's diagonal only: that particle, not its neighbours, is coupled.
  Sparse a = scalar_times_identity(50);
  a.coeffRef(2 * 7 + 1, 2 * 7 + 1) += 0.5;
  VelocityBlockFactor f;
  f.compute(a, VelocityFactorKind::scalar, FactorOrdering::metis);
  EXPECT_EQ(f.coupled_particles(), 1);
  EXPECT_LT(relative_residual_of(f, a, Eigen::VectorXd::LinSpaced(100, -1.0, 1.0)), 1e-13);
  // An x-x entry between particles 2 and 8 that y does not have: both are coupled.
  Sparse b = scalar_times_identity(12);
  b.coeffRef(2 * 2, 2 * 8) = b.coeffRef(2 * 8, 2 * 2) = -0.3;
  f.compute(b, VelocityFactorKind::scalar, FactorOrdering::amd);
  EXPECT_EQ(f.coupled_particles(), 2);
  EXPECT_LT(relative_residual_of(f, b, Eigen::VectorXd::LinSpaced(24, -1.0, 1.0)), 1e-13);
}

TEST(VelocityBlockFactor, TooLargeACoupledSetFactorisesTheWholeBlock) {
  const int limit = VelocityBlockFactor::max_coupled_particles;
  const Sparse within = scalar_times_identity(2 * limit, 0.3, 2);     // limit coupled particles
  const Sparse beyond = scalar_times_identity(2 * limit + 4, 0.3, 2); // limit + 2
  VelocityBlockFactor f, g;
  f.compute(within, VelocityFactorKind::scalar, FactorOrdering::amd);
  g.compute(beyond, VelocityFactorKind::scalar, FactorOrdering::amd);
  EXPECT_EQ(f.coupled_particles(), limit);
  EXPECT_EQ(g.coupled_particles(), -1);
  EXPECT_LT(relative_residual_of(f, within, Eigen::VectorXd::Ones(within.rows())), 1e-12);
  EXPECT_LT(relative_residual_of(g, beyond, Eigen::VectorXd::Ones(beyond.rows())), 1e-12);
  // Every particle coupled: nothing is left for the scalar factor.
  const Sparse all = scalar_times_identity(20, 0.3, 1);
  f.compute(all, VelocityFactorKind::scalar, FactorOrdering::amd);
  EXPECT_EQ(f.coupled_particles(), -1);
  EXPECT_LT(relative_residual_of(f, all, Eigen::VectorXd::Ones(all.rows())), 1e-13);
}

TEST(VelocityBlockFactor, TheCaseKeyChoosesIt) {
  for (const std::string kind : {"vector", "scalar"}) {
    CaseParameters p;
    p.block_velocity_factor = kind;
    PackedEllipse e(p);
    const Sparse m = e.step.flipped_system(e.state, e.step.time_step(e.state));
    EXPECT_EQ(e.step.factorise_block(m)->velocity_coupled_particles(),
              kind == "scalar" ? static_cast<int>(e.state.membrane.size()) : -1)
        << kind;
  }
}

TEST(VelocityBlockFactor, RefusesWhatItCannotFactorise) {
  VelocityBlockFactor f;
  const Sparse a = scalar_times_identity(20, 0.3, 5);
  for (auto kind : {VelocityFactorKind::vector, VelocityFactorKind::scalar}) {
    try {
      f.compute(-a, kind, FactorOrdering::amd);
      ADD_FAILURE() << "a negative definite block was factorised";
    } catch (const rbc::NumericalError& e) {
      EXPECT_NE(std::string(e.what()).find("not positive definite"), std::string::npos) << e.what();
    }
  }
  // Positive definite where x and y share the operator, not in the 2 x 2 block of the coupled set.
  Sparse schur_fails = scalar_times_identity(20);
  schur_fails.coeffRef(0, 1) = schur_fails.coeffRef(1, 0) = 10.0;
  EXPECT_THROW(f.compute(schur_fails, VelocityFactorKind::scalar, FactorOrdering::amd), rbc::NumericalError);
  EXPECT_THROW(f.compute(Sparse(5, 5), VelocityFactorKind::scalar, FactorOrdering::amd), rbc::NumericalError);
}
