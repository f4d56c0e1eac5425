// The sparse building blocks: CSR assembly, the three SPD solvers, the implicit viscous
// predictor's wall treatment and the pressure solver's null-space handling.
#include "solver/common/error.hpp"
#include "solver/mps/channel_lattice.hpp"
#include "solver/mps/implicit_viscous_predictor.hpp"
#include "solver/mps/neighbour_search.hpp"
#include "solver/mps/operators.hpp"
#include "solver/mps/paired_component_operator.hpp"
#include "solver/mps/pressure_solver.hpp"
#include "solver/mps/sparse_spd_solver.hpp"
#include "solver/mps/two_level_preconditioner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <utility>

using namespace rbc::mps;

namespace {
constexpr double d0 = 0.4e-6;
ChannelSpec small_channel() {
  ChannelSpec s;
  s.d0_m = d0;
  s.cells_x = 12;
  s.fluid_layers = 20;
  s.bottom_wall_velocity_m_s = Eigen::Vector2d(1e-2, 0);
  s.top_wall_velocity_m_s = Eigen::Vector2d(-1e-2, 0);
  return s;
}
/// The lattice of `lattice` with random mobile-particle velocities of ~1 mm/s.
Particles randomly_moving(const ChannelLattice& lattice, unsigned seed) {
  Particles p = lattice.build();
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1e-3);
  for (int k = 0; k < p.size(); ++k)
    if (is_mobile(p.type[static_cast<std::size_t>(k)])) p.velocity_m_s.col(k) = Eigen::Vector2d(g(rng), g(rng));
  return p;
}
/// The default viscous predictor assembled on the resting small channel (dt = 4e-5 s).
ImplicitViscousPredictor predictor_on_small_channel() {
  const ChannelSpec spec = small_channel();
  const Particles p = ChannelLattice(spec).build();
  NeighbourSearch s(3.1 * d0, spec.cells_x * d0);
  s.rebuild(p.position_m);
  ImplicitViscousPredictor pred(KernelConstants::from_square_lattice(d0, 3.1), ChannelLattice(spec).walls(), d0);
  pred.assemble(p, s.pairs(), 4e-5);
  return pred;
}
/// A resting channel lattice with its pressure-kernel pairs and number density, on which the
/// coarse-space tests solve the PPE for a prescribed u* with each method and coarse space.
struct PressureCoarseSpaceCase {
  explicit PressureCoarseSpaceCase(const ChannelSpec& spec)
      : lattice(spec), p(lattice.build()), search(2.1 * d0, spec.cells_x * d0),
        kernel(KernelConstants::from_square_lattice(d0, 2.1)), u_star(p.velocity_m_s) {
    search.rebuild(p.position_m);
    p.number_density = number_density(p.size(), search.pairs(), kernel);
  }
  /// CG iterations to the default 1e-6, and the pressure.
  std::pair<int, Eigen::VectorXd> solve(SpdSolverMethod method, double length_over_d0, double height_over_d0) const {
    PressureSolverSettings ps;
    ps.solver.method = method;
    ps.aggregate_length_over_d0 = length_over_d0;
    ps.aggregate_height_over_d0 = height_over_d0;
    Particles q = p;
    PressureSolver solver(kernel, ps);
    solver.solve(q, u_star, search.pairs(), 4e-5);
    EXPECT_LE(solver.last_report().relative_residual, 1e-6);
    return {solver.last_report().iterations, q.pressure_Pa};
  }
  ChannelLattice lattice;
  Particles p;
  NeighbourSearch search;
  KernelConstants kernel;
  Eigen::Matrix2Xd u_star;
};
} // namespace

TEST(SymmetricPairAssembler, MatchesTripletsAndReusesItsStorage) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.1, 1.0);
  SymmetricPairAssembler as;
  SymmetricCsrMatrix a;
  // A second, smaller build into the same assembler and matrix must not see the first's pairs or
  // counts. Its pairs (i, i + 2) for i = 0, 5, 10, ... leave rows 1, 3, 4, 6, ... with their diagonal only.
  struct Case { int n, row_step, first_offset, stride; };
  for (const Case& c : {Case{40, 1, 1, 7}, Case{25, 5, 2, 1000}}) {
    const int n = c.n;
    as.reset(n);
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i < n; ++i) {
      const double d = 10.0 + u(rng);
      as.add_diagonal(i, d);
      t.emplace_back(i, i, d);
    }
    for (int i = 0; i < n; i += c.row_step)
      for (int j = i + c.first_offset; j < n; j += c.stride) {
        const double v = -u(rng);
        as.add_pair(j, i, v);  // either order
        t.emplace_back(i, j, v);
        t.emplace_back(j, i, v);
      }
    SparseMatrixRM b(n, n);
    as.build(a);
    b.setFromTriplets(t.begin(), t.end());
    ASSERT_EQ(a.rows(), n);
    ASSERT_EQ(a.nonZeros(), b.nonZeros());
    const SparseMatrixRM sorted = a.sorted();
    EXPECT_EQ((Eigen::MatrixXd(sorted) - Eigen::MatrixXd(b)).cwiseAbs().maxCoeff(), 0.0) << "n = " << n;
    // The layout the one-pass build promises: the diagonal first, no column twice in a row; and
    // sorted() gives Eigen the sorted rows it requires.
    for (int r = 0; r < n; ++r) {
      ASSERT_EQ(a.inner()[a.outer()[r]], r) << "row " << r << " of n = " << n;
      std::vector<int> columns(a.inner() + a.outer()[r], a.inner() + a.outer()[r + 1]);
      std::sort(columns.begin(), columns.end());
      EXPECT_EQ(std::adjacent_find(columns.begin(), columns.end()), columns.end()) << "row " << r;
      for (int k = sorted.outerIndexPtr()[r] + 1; k < sorted.outerIndexPtr()[r + 1]; ++k)
        EXPECT_LT(sorted.innerIndexPtr()[k - 1], sorted.innerIndexPtr()[k]) << "row " << r << " of n = " << n;
    }
    // Its product is the matrix's.
    Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
    EXPECT_LT((a * x - b * x).cwiseAbs().maxCoeff(), 1e-12 * (b * x).cwiseAbs().maxCoeff()) << "n = " << n;
    int diagonal_only = 0;
    for (int r = 0; r < n; ++r) diagonal_only += a.outer()[r + 1] - a.outer()[r] == 1;
    if (c.row_step > 1) {
      EXPECT_GT(diagonal_only, 0) << "the case meant to have rows without a pair has none";
    }
  }
}

TEST(SparseSpdSolver, AllMethodsAgreeOnViscousMatrix) {
  const ImplicitViscousPredictor pred = predictor_on_small_channel();
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  Eigen::VectorXd b(pred.unknown_count());
  for (int i = 0; i < b.size(); ++i) b[i] = g(rng);
  Eigen::VectorXd reference;
  for (auto m : {SpdSolverMethod::cholmod, SpdSolverMethod::jacobi_cg, SpdSolverMethod::incomplete_cholesky_cg,
                 SpdSolverMethod::two_level_cg}) {
    SparseSpdSolver solver({m, 1e-10, 5000});
    std::vector<int> aggregates(static_cast<std::size_t>(b.size()));
    for (int i = 0; i < b.size(); ++i) aggregates[static_cast<std::size_t>(i)] = i / 16;
    solver.set_aggregates(aggregates, static_cast<int>((b.size() + 15) / 16));
    solver.set_matrix(pred.matrix());
    Eigen::VectorXd x = Eigen::VectorXd::Zero(b.size());
    const auto r = solver.solve(b, x);
    EXPECT_LT((b - pred.matrix() * x).norm() / b.norm(), 1e-9) << to_string(m);
    if (reference.size() == 0) reference = x;
    else EXPECT_LT((x - reference).norm() / reference.norm(), 1e-8) << to_string(m);
    std::printf("%s: %d iterations, residual %.2e\n", to_string(m).c_str(), r.iterations, r.relative_residual);
  }
}

TEST(SparseSpdSolver, TwoLevelCoarseLevelIsKeptOnScheduleAndRebuiltWhenItWeakens) {
  const ImplicitViscousPredictor pred = predictor_on_small_channel();
  const SparseMatrixRM a = pred.matrix().sorted();
  const auto n = a.rows();
  std::vector<int> aggregates(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) aggregates[static_cast<std::size_t>(i)] = static_cast<int>(i / 16);
  const int count = static_cast<int>((n + 15) / 16);
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) b[i] = g(rng);
  // A different matrix at every call (a growing diagonal shift), as the particles move.
  std::vector<SparseMatrixRM> shifted;
  for (int k = 0; k < 7; ++k) {
    SparseMatrixRM m = a;
    for (Eigen::Index i = 0; i < n; ++i) m.coeffRef(i, i) *= 1.0 + 0.2 * k;
    shifted.push_back(m);
  }

  SpdSolverSettings every_third{SpdSolverMethod::two_level_cg, 1e-10, 5000};
  every_third.two_level_coarse_reuse = 3;
  every_third.two_level_rebuild_iteration_ratio = 1e9; // only the schedule
  SparseSpdSolver solver(every_third);
  for (int k = 0; k < 7; ++k) {
    solver.set_aggregates(aggregates, count);
    solver.set_matrix(shifted[static_cast<std::size_t>(k)]);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    const SpdSolveReport r = solver.solve(b, x);
    EXPECT_EQ(r.coarse_level_age, k % 3) << "call " << k;
    // A kept coarse level, with the Jacobi part of the current matrix, still solves the current matrix.
    EXPECT_LT((b - shifted[static_cast<std::size_t>(k)] * x).norm() / b.norm(), 1e-9) << "call " << k;
  }

  // The early rebuild: a solve that needs more than ratio x the iterations of the fresh level's solves.
  SpdSolverSettings adaptive{SpdSolverMethod::two_level_cg, 1e-10, 5000};
  adaptive.two_level_coarse_reuse = 100;
  adaptive.two_level_rebuild_iteration_ratio = 1.5;
  SparseSpdSolver watched(adaptive);
  Eigen::VectorXd exact;
  {
    SparseSpdSolver direct({SpdSolverMethod::cholmod, 1e-10, 5000});
    direct.set_matrix(a);
    direct.solve(b, exact);
  }
  auto call = [&](const Eigen::VectorXd& guess) {
    watched.set_aggregates(aggregates, count);
    watched.set_matrix(a);
    Eigen::VectorXd x = guess;
    return watched.solve(b, x);
  };
  const SpdSolveReport fresh = call(exact); // from the solution: at most a couple of iterations
  EXPECT_EQ(fresh.coarse_level_age, 0);
  const SpdSolveReport hard = call(Eigen::VectorXd::Zero(n));
  EXPECT_EQ(hard.coarse_level_age, 1);
  ASSERT_GT(hard.iterations, 1.5 * std::max(fresh.iterations, 1));
  EXPECT_EQ(call(Eigen::VectorXd::Zero(n)).coarse_level_age, 0) << "rebuilt after the solve that weakened";
  EXPECT_EQ(call(Eigen::VectorXd::Zero(n)).coarse_level_age, 1);

  SpdSolverSettings bad = adaptive;
  bad.two_level_coarse_reuse = 0;
  EXPECT_THROW(SparseSpdSolver{bad}, rbc::InputError);
  bad = adaptive;
  bad.two_level_rebuild_iteration_ratio = 0.5;
  EXPECT_THROW(SparseSpdSolver{bad}, rbc::InputError);
}

TEST(SparseSpdSolver, PairedSolveMatchesComponentSolves) {
  const ImplicitViscousPredictor pred = predictor_on_small_channel();
  const SymmetricCsrMatrix& a = pred.matrix();
  const int m = pred.unknown_count();
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  Eigen::Matrix2Xd b(2, m);
  for (int u = 0; u < m; ++u) b.col(u) = Eigen::Vector2d(g(rng), 3.0 * g(rng));

  // The operator on interleaved components is A applied to each row of b.
  const PairedComponentOperator op(a);
  const Eigen::Map<const Eigen::VectorXd> bv(b.data(), 2 * m);
  const Eigen::VectorXd product = op * bv;
  const Eigen::Map<const Eigen::Matrix2Xd> paired(product.data(), 2, m);
  // Bit for bit: each component's sum runs over the row's entries in the order of the scalar product.
  for (int c = 0; c < 2; ++c) {
    const Eigen::VectorXd expected = a * b.row(c).transpose();
    EXPECT_EQ((paired.row(c).transpose() - expected).cwiseAbs().maxCoeff(), 0.0) << "component " << c;
  }

  Eigen::Matrix2Xd reference(2, m);
  {
    SparseSpdSolver direct({SpdSolverMethod::cholmod, 1e-10, 1});
    direct.set_matrix(a);
    for (int c = 0; c < 2; ++c) {
      Eigen::VectorXd x = Eigen::VectorXd::Zero(m);
      direct.solve(b.row(c).transpose(), x);
      reference.row(c) = x.transpose();
    }
  }
  for (auto method : {SpdSolverMethod::cholmod, SpdSolverMethod::jacobi_cg, SpdSolverMethod::incomplete_cholesky_cg,
                      SpdSolverMethod::two_level_cg}) {
    SparseSpdSolver solver({method, 1e-10, 5000});
    std::vector<int> aggregates(static_cast<std::size_t>(m));
    for (int i = 0; i < m; ++i) aggregates[static_cast<std::size_t>(i)] = i / 16;
    solver.set_aggregates(aggregates, (m + 15) / 16);
    solver.set_matrix(a);
    Eigen::Matrix2Xd x = Eigen::Matrix2Xd::Zero(2, m);
    const auto r = solver.solve_paired(b, x, b.norm());
    Eigen::Matrix2Xd residual(2, m);
    for (int c = 0; c < 2; ++c) residual.row(c) = (b.row(c).transpose() - a * x.row(c).transpose()).transpose();
    EXPECT_LT(residual.norm() / b.norm(), 1e-9) << to_string(method);
    EXPECT_LE(r.relative_residual, 1e-10 * (1 + 1e-6)) << to_string(method);
    EXPECT_LT((x - reference).norm() / reference.norm(), 1e-8) << to_string(method);
    std::printf("%s, both components: %d iterations, residual %.2e\n", to_string(method).c_str(), r.iterations,
                r.relative_residual);
  }
}

TEST(ImplicitViscousPredictor, ComponentsTogetherMatchSeparateSolves) {
  const ChannelSpec spec = small_channel();
  const ChannelLattice lattice(spec);
  const Particles p = randomly_moving(lattice, 13);
  NeighbourSearch s(3.1 * d0, spec.cells_x * d0);
  s.rebuild(p.position_m);
  const Eigen::Matrix2Xd f = Eigen::Matrix2Xd::Constant(2, p.size(), 3.0e4);
  for (auto method : {SpdSolverMethod::jacobi_cg, SpdSolverMethod::two_level_cg}) {
    Eigen::Matrix2Xd u[2];
    for (int together = 0; together < 2; ++together) {
      ViscousPredictorSettings vs;
      vs.solver = {method, 1e-10, 5000};
      vs.solve_components_together = together == 1;
      ImplicitViscousPredictor pred(KernelConstants::from_square_lattice(d0, 3.1), lattice.walls(), d0, vs);
      pred.assemble(p, s.pairs(), 4e-5);
      u[together] = pred.solve(p, f);
      EXPECT_EQ(pred.last_report().components_together, together == 1);
      if (together == 1) {
        EXPECT_EQ(pred.last_report().component[1].iterations, 0);
      }
    }
    EXPECT_LT((u[0] - u[1]).norm() / u[0].norm(), 1e-9) << to_string(method);
  }
  // At the default tolerance the step's residual bound holds over both components together.
  ImplicitViscousPredictor pred(KernelConstants::from_square_lattice(d0, 3.1), lattice.walls(), d0);
  pred.assemble(p, s.pairs(), 4e-5);
  (void)pred.solve(p, f);
  EXPECT_LE(pred.last_report().component[0].relative_residual, 1e-3);
}

TEST(ImplicitViscousPredictor, LinearCouetteProfileIsSteadyToSolverTolerance) {
  // u = U_b + (U_t - U_b) y/H through both wall velocities: the Morris extrapolation makes
  // the discrete viscous term vanish, so u* = u.
  const ChannelSpec spec = small_channel();
  const ChannelLattice lattice(spec);
  Particles p = lattice.build();
  const double H = lattice.gap_m();
  for (int k = 0; k < p.size(); ++k)
    if (is_mobile(p.type[static_cast<std::size_t>(k)]))
      p.velocity_m_s(0, k) = 1e-2 - 2e-2 * p.position_m(1, k) / H;
  NeighbourSearch s(3.1 * d0, spec.cells_x * d0);
  s.rebuild(p.position_m);
  ImplicitViscousPredictor pred(KernelConstants::from_square_lattice(d0, 3.1), lattice.walls(), d0,
                                {{SpdSolverMethod::cholmod, 1e-10, 100}, 0.1});
  pred.assemble(p, s.pairs(), 4e-5);
  const Eigen::Matrix2Xd u = pred.solve(p, Eigen::Matrix2Xd::Zero(2, p.size()));
  const double err = (u - p.velocity_m_s).cwiseAbs().maxCoeff() / 1e-2;
  std::printf("linear Couette profile after one implicit step: max change %.3e of u0\n", err);
  EXPECT_LT(err, 1e-10);
}

TEST(ImplicitViscousPredictor, CoupledBlockPathMatchesComponentPath) {
  const ChannelSpec spec = small_channel();
  const ChannelLattice lattice(spec);
  const Particles p = randomly_moving(lattice, 9);
  NeighbourSearch s(3.1 * d0, spec.cells_x * d0);
  s.rebuild(p.position_m);
  ViscousPredictorSettings vs{{SpdSolverMethod::cholmod, 1e-10, 100}, 0.1};
  ImplicitViscousPredictor a(KernelConstants::from_square_lattice(d0, 3.1), lattice.walls(), d0, vs);
  ImplicitViscousPredictor b(KernelConstants::from_square_lattice(d0, 3.1), lattice.walls(), d0, vs);
  a.assemble(p, s.pairs(), 4e-5);
  b.assemble(p, s.pairs(), 4e-5);
  const Eigen::Matrix2Xd f = Eigen::Matrix2Xd::Constant(2, p.size(), 3.0e4);
  const Eigen::Matrix2Xd ua = a.solve(p, f);
  b.add_coupled_block({{0, 0, 0.0}});  // a zero block switches to the 2n path
  const Eigen::Matrix2Xd ub = b.solve(p, f);
  EXPECT_TRUE(b.last_report().coupled);
  EXPECT_LT((ua - ub).norm() / ua.norm(), 1e-9);
  // Two-level CG (the default) on the coupled 2n path, interleaved aggregates.
  ViscousPredictorSettings tight;
  tight.solver.method = SpdSolverMethod::two_level_cg;
  tight.solver.relative_tolerance = 1e-10;
  tight.extrapolate_warm_start = false;
  ImplicitViscousPredictor c(KernelConstants::from_square_lattice(d0, 3.1), lattice.walls(), d0, tight);
  c.assemble(p, s.pairs(), 4e-5);
  c.add_coupled_block({{0, 0, 0.0}});
  const Eigen::Matrix2Xd uc = c.solve(p, f);
  EXPECT_LT((ua - uc).norm() / ua.norm(), 1e-8);
}

TEST(PressureSolver, NullSpaceHandledAndDivergenceRemoved) {
  const ChannelSpec spec = small_channel();
  const ChannelLattice lattice(spec);
  Particles p = lattice.build();
  NeighbourSearch s(3.1 * d0, spec.cells_x * d0);
  s.rebuild(p.position_m);
  const auto k = KernelConstants::from_square_lattice(d0, 2.1);
  p.number_density = number_density(p.size(), s.pairs(), k);
  // A divergent perturbation of the fluid velocity.
  Eigen::Matrix2Xd u_star = p.velocity_m_s;
  const double H = lattice.gap_m(), L = lattice.periodic_length_m();
  for (int i = 0; i < p.size(); ++i)
    if (is_mobile(p.type[static_cast<std::size_t>(i)])) {
      const double x = p.position_m(0, i), y = p.position_m(1, i);
      u_star(0, i) = 1e-3 * std::sin(2 * M_PI * x / L) * std::sin(M_PI * y / H);
    }
  const double dt = 4e-5;
  // Both CG methods on the singular system (epsilon = 0) against CHOLMOD with the tiny
  // compressibility shift: the same pressure up to the tolerance.
  PressureSolverSettings ps;
  ps.solver = {SpdSolverMethod::cholmod, 1e-10, 100};
  PressureSolver solver(k, ps);
  PressureSolverSettings iterative;
  iterative.relative_compressibility = 0.0;
  iterative.solver.relative_tolerance = 1e-10;
  std::vector<Particles> iterative_results;
  for (auto m : {SpdSolverMethod::jacobi_cg, SpdSolverMethod::two_level_cg}) {
    iterative.solver.method = m;
    Particles q = p;
    PressureSolver(k, iterative).solve(q, u_star, s.pairs(), dt);
    iterative_results.push_back(q);
  }
  solver.solve(p, u_star, s.pairs(), dt);
  for (const auto& q : iterative_results)
    EXPECT_LT((q.pressure_Pa - p.pressure_Pa).norm() / p.pressure_Pa.norm(), 1e-6);
  double mean = 0.0;
  int m = 0;
  for (int i = 0; i < p.size(); ++i)
    if (has_pressure(p.type[static_cast<std::size_t>(i)])) {
      mean += p.pressure_Pa[i];
      ++m;
    }
  EXPECT_NEAR(mean / m, 0.0, 1e-12 * p.pressure_Pa.cwiseAbs().maxCoeff());
  EXPECT_TRUE(p.pressure_Pa.allFinite());
  const Eigen::Matrix2Xd u = solver.corrected_velocity(p, u_star, s.pairs(), dt);
  const auto div0 = divergence(u_star, s.pairs(), k);
  const auto div1 = divergence(u, s.pairs(), k);
  double before = 0.0, after = 0.0;
  for (int i = 0; i < p.size(); ++i)
    if (is_mobile(p.type[static_cast<std::size_t>(i)])) {
      before += div0[i] * div0[i];
      after += div1[i] * div1[i];
    }
  std::printf("PPE projection: |div u| reduced by a factor %.1f\n", std::sqrt(before / after));
  EXPECT_LT(after, 0.2 * before);  // the MPS projection is approximate (different Laplacian and gradient)
}

TEST(SpatialAggregates, LayersSpanThePeriodAndKeepEachRowTogether) {
  const ChannelSpec spec = small_channel();
  const ChannelLattice lattice(spec);
  Particles p = lattice.build();
  // Slide the rows as a shear flow does and jitter every particle by up to 0.3 d0 in y: bins
  // centred on the rows keep each row in one layer.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.3 * d0, 0.3 * d0);
  std::vector<int> all;
  for (int k = 0; k < p.size(); ++k) {
    p.position_m(0, k) += 0.37 * p.position_m(1, k);
    p.position_m(1, k) += jitter(rng);
    all.push_back(k);
  }
  std::vector<int> layer;
  const int count = spatial_aggregates(p.position_m, all, std::numeric_limits<double>::infinity(), d0, layer);
  const int rows = spec.fluid_layers + 2 * (spec.wall_layers + spec.dummy_layers);
  EXPECT_EQ(count, rows);
  const Particles rest = lattice.build();
  for (int a = 0; a < p.size(); ++a)
    for (int b = a + 1; b < p.size(); b += 7) {
      const bool same_row = std::abs(rest.position_m(1, a) - rest.position_m(1, b)) < 0.5 * d0;
      EXPECT_EQ(layer[static_cast<std::size_t>(a)] == layer[static_cast<std::size_t>(b)], same_row) << a << " " << b;
    }
  // Finite bins: 12 d0 of period in 4 d0 columns, rows in 4 d0 bands.
  std::vector<int> square;
  const int squares = spatial_aggregates(rest.position_m, all, 4.0 * d0, 4.0 * d0, square);
  EXPECT_EQ(squares, 3 * ((rows + 3) / 4));
}

TEST(SpatialAggregates, BinSizesOutsideTheirRangeAreRefused) {
  const auto k = KernelConstants::from_square_lattice(d0, 2.1);
  const ChannelWalls walls = ChannelLattice(small_channel()).walls();
  for (double bad : {0.3, 101.0, 0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    PressureSolverSettings ps;
    ps.aggregate_height_over_d0 = bad;
    EXPECT_THROW(PressureSolver(k, ps), rbc::InputError) << bad;
    ps = {};
    ps.aggregate_length_over_d0 = bad;
    EXPECT_THROW(PressureSolver(k, ps), rbc::InputError) << bad;
    ViscousPredictorSettings vs;
    vs.aggregate_length_over_d0 = bad;
    EXPECT_THROW(ImplicitViscousPredictor(k, walls, d0, vs), rbc::InputError) << bad;
    vs = {};
    vs.aggregate_height_over_d0 = bad;
    EXPECT_THROW(ImplicitViscousPredictor(k, walls, d0, vs), rbc::InputError) << bad;
  }
  // Only the length may be infinite (layers); the messages name the key.
  auto message = [](auto make) {
    try {
      make();
    } catch (const rbc::InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  PressureSolverSettings infinite_height;
  infinite_height.aggregate_height_over_d0 = std::numeric_limits<double>::infinity();
  EXPECT_NE(message([&] { PressureSolver(k, infinite_height); }).find("aggregate_height_over_d0"), std::string::npos);
  ViscousPredictorSettings tall;
  tall.aggregate_height_over_d0 = 200.0;
  const std::string viscous = message([&] { ImplicitViscousPredictor(k, walls, d0, tall); });
  EXPECT_NE(viscous.find("viscous predictor"), std::string::npos) << viscous;
  EXPECT_NE(viscous.find("aggregate_height_over_d0"), std::string::npos) << viscous;
  PressureSolverSettings minus_infinity;
  minus_infinity.aggregate_length_over_d0 = -std::numeric_limits<double>::infinity();
  try {
    PressureSolver(k, minus_infinity);
    ADD_FAILURE() << "a length of -infinity was accepted";
  } catch (const rbc::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("aggregate_length_over_d0"), std::string::npos) << e.what();
  }
}

TEST(PressureSolver, LayerCoarseSpaceSolvesAnXAverageSourceInAFewIterations) {
  // A divergence that depends on y alone, as the sliding rows next to a sheared wall drive (the
  // finding behind the layer default, BENCHMARKS.md): on the lattice its pressure is constant
  // along each row, so it lies in the coarse space of one-row layers, and CG needs almost no
  // iterations (the additive Jacobi term keeps them from being one: M^-1 A = I + D^-1 A on that
  // space, condition number <= 3); Jacobi-CG needs more as the channel gets taller, and so do
  // squares of 4.2 d0, whose piecewise-constant interpolation jumps across every square.
  ChannelSpec spec = small_channel();
  spec.fluid_layers = 60;
  PressureCoarseSpaceCase c(spec);
  const double H = c.lattice.gap_m();
  for (int i = 0; i < c.p.size(); ++i)
    if (is_mobile(c.p.type[static_cast<std::size_t>(i)])) c.u_star(1, i) = 1e-3 * std::sin(M_PI * c.p.position_m(1, i) / H);
  const int layers = c.solve(SpdSolverMethod::two_level_cg, std::numeric_limits<double>::infinity(), 1.0).first;
  const int squares = c.solve(SpdSolverMethod::two_level_cg, 4.2, 4.2).first;
  const int jacobi = c.solve(SpdSolverMethod::jacobi_cg, 1.0, 1.0).first;
  std::printf("y-only PPE source, CG iterations to 1e-6: layers %d, 4.2 d0 squares %d, Jacobi %d\n", layers, squares, jacobi);
  EXPECT_LE(layers, 8);
  EXPECT_LT(2 * layers, squares);
  EXPECT_LT(2 * layers, jacobi);
}

TEST(PressureSolver, LayerCoarseSpaceStillConvergesOnALongWaveAlongX) {
  // The other side of the layer default: a source that varies along x (one wave across the
  // period) has no part in the layer space, so layers do not help it (here they need ~20 % more
  // iterations than Jacobi-CG), and squares of 4.2 d0 are the coarse space for such flows
  // (BENCHMARKS.md). CG must still reach its tolerance with layers, and not fall far behind.
  ChannelSpec spec = small_channel();
  spec.cells_x = 60;
  spec.fluid_layers = 60;
  PressureCoarseSpaceCase c(spec);
  const double H = c.lattice.gap_m(), L = c.lattice.periodic_length_m();
  for (int i = 0; i < c.p.size(); ++i)
    if (is_mobile(c.p.type[static_cast<std::size_t>(i)]))
      c.u_star(0, i) = 1e-3 * std::sin(2 * M_PI * c.p.position_m(0, i) / L) * std::sin(M_PI * c.p.position_m(1, i) / H);
  const auto [layers, p_layers] = c.solve(SpdSolverMethod::two_level_cg, std::numeric_limits<double>::infinity(), 1.0);
  const auto [squares, p_squares] = c.solve(SpdSolverMethod::two_level_cg, 4.2, 4.2);
  const auto [jacobi, p_jacobi] = c.solve(SpdSolverMethod::jacobi_cg, 1.0, 1.0);
  std::printf("x-wave PPE source, CG iterations to 1e-6: layers %d, 4.2 d0 squares %d, Jacobi %d\n", layers, squares, jacobi);
  EXPECT_LT(layers, 2 * jacobi);
  EXPECT_LT((p_layers - p_squares).norm(), 1e-5 * p_squares.norm());
  EXPECT_LT((p_layers - p_jacobi).norm(), 1e-5 * p_squares.norm());
}

TEST(TwoLevelPreconditioner, KeptCoarseLevelRenewsTheJacobiPartExactly) {
  // M^-1 = D^-1 + P A_c^-1 P^T: keeping the coarse level of A1 for A2 must give D2^-1 + P A_c1^-1 P^T,
  // whatever the position of the diagonal in a row (first in the assembler's rows, anywhere in a
  // copy of an Eigen matrix, here one with sorted rows).
  const ImplicitViscousPredictor pred = predictor_on_small_channel();
  const SparseMatrixRM a1 = pred.matrix().sorted();
  SparseMatrixRM a2 = a1;
  for (Eigen::Index i = 0; i < a2.rows(); ++i) a2.coeffRef(i, i) *= 1.0 + 0.01 * static_cast<double>(i % 7);
  const auto n = a1.rows();
  auto aggregates = std::make_shared<std::vector<int>>(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) (*aggregates)[static_cast<std::size_t>(i)] = static_cast<int>(i / 16);
  const int count = static_cast<int>((n + 15) / 16);
  Eigen::VectorXd r(n);
  for (Eigen::Index i = 0; i < n; ++i) r[i] = std::sin(0.37 * static_cast<double>(i)) + 0.5;
  for (const SymmetricCsrMatrix& m1 : {pred.matrix(), SymmetricCsrMatrix(a1)}) {
    ASSERT_EQ((m1.sorted() - a1).norm(), 0.0);
    TwoLevelPreconditioner fresh;
    fresh.set_aggregates(aggregates, count);
    fresh.compute(m1);
    TwoLevelPreconditioner kept;
    kept.set_aggregates(aggregates, count);
    kept.compute(m1);
    kept.keep_coarse_level(true);
    const SymmetricCsrMatrix m2(a2);
    kept.compute(m2);
    const Eigen::VectorXd expected = fresh.solve(r) + (a2.diagonal().cwiseInverse() - a1.diagonal().cwiseInverse()).cwiseProduct(r);
    EXPECT_LT((kept.solve(r) - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff());
  }
}

TEST(SymmetricCsrMatrix, ScaledProductsAndACopyOfAnUncompressedEigenMatrix) {
  // An Eigen matrix filled by insert() is not compressed; the copy must hold only its entries.
  SparseMatrixRM e(4, 4);
  const double entries[][3] = {{0, 0, 4}, {0, 2, -1}, {1, 1, 3}, {2, 0, -1}, {2, 2, 5}, {3, 3, 2}};
  for (const auto& t : entries) e.insert(static_cast<int>(t[0]), static_cast<int>(t[1])) = t[2];
  ASSERT_FALSE(e.isCompressed());
  const SymmetricCsrMatrix a(e);
  EXPECT_EQ(a.nonZeros(), 6);
  EXPECT_EQ((a.sorted() - e).norm(), 0.0);
  // A product subtracted, which reaches SymmetricCsrMatrix::add_product with alpha = -1.
  const Eigen::VectorXd x = Eigen::Vector4d(1.0, -2.0, 0.5, 3.0);
  const Eigen::VectorXd ex = e * x;
  Eigen::VectorXd y = Eigen::VectorXd::Constant(4, 1.0);
  y.noalias() -= a * x;
  EXPECT_LT((y - (Eigen::VectorXd::Constant(4, 1.0) - ex)).norm(), 1e-14);
  EXPECT_LT((Eigen::VectorXd(a * x) - ex).norm(), 1e-14);
}

TEST(ImplicitViscousPredictor, NoUnknownsWithTheDefaultSolvers) {
  // A configuration without fluid (every mobile particle made a dummy) or without any pressure
  // unknown must not reach CHOLMOD with a 0 x 0 coarse matrix or take the mean of nothing.
  const ChannelSpec spec = small_channel();
  const ChannelLattice lattice(spec);
  Particles p = lattice.build();
  for (auto& t : p.type)
    if (is_mobile(t)) t = ParticleType::dummy;
  NeighbourSearch s(3.1 * d0, spec.cells_x * d0);
  s.rebuild(p.position_m);
  ImplicitViscousPredictor pred(KernelConstants::from_square_lattice(d0, 3.1), lattice.walls(), d0);
  pred.assemble(p, s.pairs(), 4e-5);
  EXPECT_EQ(pred.unknown_count(), 0);
  const Eigen::Matrix2Xd u = pred.solve(p, Eigen::Matrix2Xd::Zero(2, p.size()));
  EXPECT_EQ(u, p.velocity_m_s);
  for (auto& t : p.type) t = ParticleType::dummy;
  const auto k = KernelConstants::from_square_lattice(d0, 2.1);
  p.number_density = number_density(p.size(), s.pairs(), k);
  p.pressure_Pa.setConstant(3.0);
  PressureSolver(k).solve(p, u, s.pairs(), 4e-5);
  EXPECT_EQ(p.pressure_Pa.cwiseAbs().maxCoeff(), 0.0);
}
