// End-to-end step timer (issue 4): runs the benchmark shear channel for a fixed number of
// steps at each size and prints a Markdown table of microseconds per particle-step with the
// split, for BENCHMARKS.md. Usage: mps-step-timer [steps=200] [side ...]
#include "solver/mps/benchmarks/shear_channel_case.hpp"

#include "solver/common/error.hpp"

#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

using namespace rbc::mps;

int main(int argc, char** argv) {
  try {
    long steps = 200;
    std::vector<int> sides = {50, 100, 200, 316};
    if (argc > 1) {
      steps = std::strtol(argv[1], nullptr, 10);
      rbc::require(steps > 0, "mps-step-timer: steps must be a positive integer, got '", argv[1], "'");
    }
    if (argc > 2) {
      sides.clear();
      for (int a = 2; a < argc; ++a) {
        const int side = static_cast<int>(std::strtol(argv[a], nullptr, 10));
        rbc::require(side >= 12 && side <= 2000, "mps-step-timer: side must be in [12, 2000], got '", argv[a], "'");
        sides.push_back(side);
      }
    }
    // The machine is shared: print the load next to the numbers, and CPU time beside wall time.
    if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
      char load[128] = {};
      if (std::fgets(load, sizeof load, f)) std::printf("load average at start: %s\n", load);
      std::fclose(f);
    }
    std::printf("| particles | steps | dt_s | us/particle-step (wall) | (cpu) | neighbours | viscous assembly | viscous solve | "
                "pressure assembly | pressure solve | rest | viscous it/step | pressure it/step |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (int side : sides) {
      ChannelFlow flow(bench::shear_channel(side));
      bench::warm_up(flow);
      StepTimings sum;
      const auto t0 = std::chrono::steady_clock::now();
      const std::clock_t c0 = std::clock();
      for (long s = 0; s < steps; ++s) {
        flow.step();
        const auto& t = flow.last_timings();
        sum.neighbours_s += t.neighbours_s;
        sum.number_density_s += t.number_density_s;
        sum.viscous_assembly_s += t.viscous_assembly_s;
        sum.viscous_solve_s += t.viscous_solve_s;
        sum.pressure_assembly_s += t.pressure_assembly_s;
        sum.pressure_solve_s += t.pressure_solve_s;
        sum.correction_s += t.correction_s;
        sum.viscous_iterations += t.viscous_iterations;
        sum.pressure_iterations += t.pressure_iterations;
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      const int n = flow.particles().size();
      const double per = 1e6 / (static_cast<double>(steps) * n);
      std::printf("| %d | %ld | %.2e | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.1f | %.1f |\n", n,
                  steps, flow.last_time_step().dt_s, wall * per, cpu * per, sum.neighbours_s * per, sum.viscous_assembly_s * per,
                  sum.viscous_solve_s * per, sum.pressure_assembly_s * per, sum.pressure_solve_s * per,
                  (sum.number_density_s + sum.correction_s) * per, static_cast<double>(sum.viscous_iterations) / steps,
                  static_cast<double>(sum.pressure_iterations) / steps);
      std::fflush(stdout);
    }
    return 0;
  } catch (const rbc::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
