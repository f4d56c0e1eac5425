// Cost of one coupled step (solver/rbc/coupled_step.hpp) at the paper's resolution
// (20 x 20 um, d0 = 0.4 um, ~2,900 particles, ~7,700 unknowns) at the production step
// (Courant 1): the canonical case (Ca_B = 1, alpha = 1) and the stiffest one (Ca_B = 0.05).
// Issue 5's target: the canonical case to gamma t = 200 in <= 60 s, i.e. <= 12 ms per step at
// Courant 1 (5,000 steps) or <= 24 ms at Courant 2 (2,500 steps, the main job). Counters: sparse
// factorisations and GMRES iterations per step. The initial packing (part of every run) is done
// before the timed steps. The cell is the one the runs use: the biconcave shape of Appendix A (48
// particles), relaxed by shape_prep in memory exactly as rbc-shape does (0.4 s, once).
#include "shape_prep/shape_preparation.hpp"
#include "solver/rbc/case_reader.hpp"
#include "solver/rbc/cell_placement.hpp"
#include "solver/rbc/coupled_step.hpp"

#include <benchmark/benchmark.h>

using namespace rbc::coupled;

namespace {
const rbc::membrane::ShapeFile& biconcave_shape() {
  static const rbc::membrane::ShapeFile shape =
      rbc::shape_prep::ShapePreparation(rbc::shape_prep::ShapeParameters{}).compute().shape;
  return shape;
}

void coupled_step(benchmark::State& bench, const std::vector<std::string>& set, int start_up_steps = 5) {
  const CaseParameters p = read_case(std::nullopt, set);
  const auto& shape = biconcave_shape();
  const Channel channel = make_channel(p);
  const MembraneModel model = make_membrane_model(p, shape);
  PlacementReport report;
  CoupledState s = place_cell(p, channel, shape, report);
  CoupledStep step(p, channel, model);
  step.pack(s, p.packing_iterations);
  for (int k = 0; k < start_up_steps; ++k) step.advance(s, step.time_step(s)); // start-up
  double factorisations = 0, iterations = 0;
  for (auto _ : bench) {
    const StepDiagnostics d = step.advance(s, step.time_step(s));
    factorisations += d.factorisations;
    iterations += d.iterations;
  }
  bench.counters["factorisations_per_step"] = benchmark::Counter(factorisations, benchmark::Counter::kAvgIterations);
  bench.counters["gmres_iterations_per_step"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
  bench.counters["unknowns"] = step.unknowns();
}
} // namespace

BENCHMARK_CAPTURE(coupled_step, canonical_ca1_alpha1, std::vector<std::string>{})
    ->Unit(benchmark::kMillisecond)->Iterations(40);
BENCHMARK_CAPTURE(coupled_step, stiffest_ca0_05_alpha1, std::vector<std::string>{"ca_b=0.05"})
    ->Unit(benchmark::kMillisecond)->Iterations(40);
// The same two with the factors made on a second thread (background_factorisation.hpp): wall time, since
// the second thread's CPU time is not the solver thread's. Timed after 60 steps, once the flow has
// started up: in the first steps the velocities change fast and the predicted states lag (steps 5-45:
// 28.0 GMRES iterations a step against 21.3 over steps 0-200).
BENCHMARK_CAPTURE(coupled_step, canonical_ca1_alpha1_background3, std::vector<std::string>{"background_refactor_every_steps=3"}, 60)
    ->Unit(benchmark::kMillisecond)->Iterations(40)->UseRealTime();
BENCHMARK_CAPTURE(coupled_step, stiffest_ca0_05_alpha1_background3,
                  std::vector<std::string>{"ca_b=0.05", "background_refactor_every_steps=3"}, 60)
    ->Unit(benchmark::kMillisecond)->Iterations(40)->UseRealTime();
// What `bash ci/main-job` runs (reproduction/cases/canonical_courant2.toml): Courant 2 (2,500 steps to
// gamma t = 200, so <= 24 ms per step meets the 60 s target), GMRES to 1e-8, the scalar velocity factor,
// the factors made on the second core; timed after 150 steps (gamma t = 12), past the start-up, whose
// steps need more GMRES iterations (24 a step after 30 steps against ~18 over a whole run).
namespace {
const std::vector<std::string> main_job{"courant=2", "dt_max_s=8e-5", "density_source_gamma=0.04",
                                        "coupled_gmres_tolerance=1e-8", "block_velocity_factor=scalar",
                                        "background_refactor_every_steps=3"};
}
BENCHMARK_CAPTURE(coupled_step, canonical_ca1_alpha1_main_job, main_job, 150)
    ->Unit(benchmark::kMillisecond)->Iterations(40)->UseRealTime();
BENCHMARK_CAPTURE(coupled_step, stiffest_ca0_05_alpha1_main_job,
                  [] { auto v = main_job; v.push_back("ca_b=0.05"); return v; }(), 150)
    ->Unit(benchmark::kMillisecond)->Iterations(40)->UseRealTime();
// The canonical case without them, timed after the same start-up, for comparison.
BENCHMARK_CAPTURE(coupled_step, canonical_ca1_alpha1_after60, std::vector<std::string>{}, 60)
    ->Unit(benchmark::kMillisecond)->Iterations(40);
// The same two with the solver of the archived runs (before 2026-12-22): METIS ordering, the Schur
// approximation's uniform pressure mode not deflated (block_preconditioner.hpp), left-preconditioned
// GMRES from zero; and the canonical case with session 23's solver (only the GMRES of then).
namespace {
const std::vector<std::string> archived_block{"deflate_uniform_pressure=false", "block_factor_ordering=metis",
                                              "coupled_gmres=left_preconditioned"};
std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}
} // namespace
BENCHMARK_CAPTURE(coupled_step, canonical_ca1_alpha1_archived_block, archived_block)
    ->Unit(benchmark::kMillisecond)->Iterations(40);
BENCHMARK_CAPTURE(coupled_step, stiffest_ca0_05_alpha1_archived_block, with({"ca_b=0.05"}, archived_block))
    ->Unit(benchmark::kMillisecond)->Iterations(40);
BENCHMARK_CAPTURE(coupled_step, canonical_ca1_alpha1_left_gmres, std::vector<std::string>{"coupled_gmres=left_preconditioned"})
    ->Unit(benchmark::kMillisecond)->Iterations(40);
// The same two with the earlier preconditioner (a kept LDL^T of the whole system), for comparison.
BENCHMARK_CAPTURE(coupled_step, canonical_ca1_alpha1_ldlt, std::vector<std::string>{"coupled_preconditioner=ldlt"})
    ->Unit(benchmark::kMillisecond)->Iterations(40);
BENCHMARK_CAPTURE(coupled_step, stiffest_ca0_05_alpha1_ldlt,
                  std::vector<std::string>{"ca_b=0.05", "coupled_preconditioner=ldlt"})
    ->Unit(benchmark::kMillisecond)->Iterations(40);
// The canonical case at looser GMRES tolerances (coupled_gmres_tolerance, default 1e-11).
BENCHMARK_CAPTURE(coupled_step, canonical_ca1_alpha1_tol1e_10, std::vector<std::string>{"coupled_gmres_tolerance=1e-10"})
    ->Unit(benchmark::kMillisecond)->Iterations(40);
BENCHMARK_CAPTURE(coupled_step, canonical_ca1_alpha1_tol1e_9, std::vector<std::string>{"coupled_gmres_tolerance=1e-9"})
    ->Unit(benchmark::kMillisecond)->Iterations(40);
// Issue 9's hard cases (residual membrane stress), at the same production step.
BENCHMARK_CAPTURE(coupled_step, issue9_rest_theta0_0_kb2e_9,
                  std::vector<std::string>{"natural_state=uniform", "theta0_uniform_rad=0", "wall_speed_m_s=0",
                                           "k_b_N=2e-9"})
    ->Unit(benchmark::kMillisecond)->Iterations(40);
BENCHMARK_CAPTURE(coupled_step, issue9_shear_theta0_0_ca0_5,
                  std::vector<std::string>{"natural_state=uniform", "theta0_uniform_rad=0", "ca_b=0.5"})
    ->Unit(benchmark::kMillisecond)->Iterations(40);
BENCHMARK_CAPTURE(coupled_step, issue9_shear_alpha3_5_ca5, std::vector<std::string>{"alpha=3.5", "ca_b=5"})
    ->Unit(benchmark::kMillisecond)->Iterations(40);
BENCHMARK_MAIN();
