// Google Benchmark of the MPS step (issue 4): microseconds per particle-step of a periodic
// shear channel at ~2,700 to ~100k particles, with the split of the step into neighbour
// search, assembly and each solve as counters, and the solver comparison that chose the
// default (Jacobi-CG vs incomplete-Cholesky CG vs CHOLMOD vs two-level CG, whose coarse space is the
// solves' default, layers one particle row high; on the step's own matrices).
#include "solver/mps/benchmarks/shear_channel_case.hpp"

#include <benchmark/benchmark.h>

using namespace rbc::mps;

namespace {

void set_split_counters(benchmark::State& state, const StepTimings& sum, long steps, int particles) {
  const double per = 1e6 / (static_cast<double>(steps) * particles);
  state.counters["us_per_particle_step"] = sum.total_s * per;
  state.counters["neighbours_us"] = sum.neighbours_s * per;
  state.counters["viscous_assembly_us"] = sum.viscous_assembly_s * per;
  state.counters["viscous_solve_us"] = sum.viscous_solve_s * per;
  state.counters["pressure_assembly_us"] = sum.pressure_assembly_s * per;
  state.counters["pressure_solve_us"] = sum.pressure_solve_s * per;
  state.counters["rest_us"] = (sum.number_density_s + sum.correction_s) * per;
  state.counters["viscous_iterations"] = static_cast<double>(sum.viscous_iterations) / steps;
  state.counters["pressure_iterations"] = static_cast<double>(sum.pressure_iterations) / steps;
  state.counters["particles"] = particles;
}

void accumulate(StepTimings& sum, const StepTimings& t) {
  sum.neighbours_s += t.neighbours_s;
  sum.number_density_s += t.number_density_s;
  sum.viscous_assembly_s += t.viscous_assembly_s;
  sum.viscous_solve_s += t.viscous_solve_s;
  sum.pressure_assembly_s += t.pressure_assembly_s;
  sum.pressure_solve_s += t.pressure_solve_s;
  sum.correction_s += t.correction_s;
  sum.total_s += t.total_s;
  sum.viscous_iterations += t.viscous_iterations;
  sum.pressure_iterations += t.pressure_iterations;
}

void BM_ShearChannelStep(benchmark::State& state) {
  ChannelFlow flow(bench::shear_channel(static_cast<int>(state.range(0))));
  bench::warm_up(flow);
  StepTimings sum;
  long steps = 0;
  for (auto _ : state) {
    flow.step();
    accumulate(sum, flow.last_timings());
    ++steps;
  }
  set_split_counters(state, sum, steps, flow.particles().size());
}
BENCHMARK(BM_ShearChannelStep)->Arg(50)->Arg(100)->Arg(200)->Arg(316)->Unit(benchmark::kMillisecond)->UseRealTime();

// Solver comparison at the paper's size: each method on the same viscous / pressure
// matrices of a warmed-up channel, warm-started from the current velocity / pressure as in
// the step (CHOLMOD: factorisation + solve every step, since the matrix changes each step).
void BM_SolverChoice(benchmark::State& state) {
  const bool pressure = state.range(0) == 1;
  const auto method = static_cast<SpdSolverMethod>(state.range(1));
  auto settings = bench::shear_channel(50);
  settings.viscous.solver.method = method;
  settings.pressure.solver.method = method;
  if (method != SpdSolverMethod::jacobi_cg && settings.pressure.relative_compressibility == 0.0)
    settings.pressure.relative_compressibility = 1e-8;
  ChannelFlow flow(settings);
  bench::warm_up(flow);
  double solve_s = 0.0;
  long steps = 0, iterations = 0;
  for (auto _ : state) {
    flow.step();
    const auto& t = flow.last_timings();
    solve_s += pressure ? t.pressure_solve_s : t.viscous_solve_s;
    iterations += pressure ? t.pressure_iterations : t.viscous_iterations;
    ++steps;
  }
  state.SetLabel(std::string(pressure ? "pressure/" : "viscous/") + to_string(method));
  state.counters["solve_ms_per_step"] = 1e3 * solve_s / steps;
  state.counters["iterations_per_step"] = static_cast<double>(iterations) / steps;
}
BENCHMARK(BM_SolverChoice)
    ->ArgsProduct({{0, 1}, {static_cast<long>(SpdSolverMethod::jacobi_cg), static_cast<long>(SpdSolverMethod::incomplete_cholesky_cg),
                            static_cast<long>(SpdSolverMethod::cholmod), static_cast<long>(SpdSolverMethod::two_level_cg)}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

} // namespace

BENCHMARK_MAIN();
