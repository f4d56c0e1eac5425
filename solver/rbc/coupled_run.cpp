#include "solver/rbc/coupled_run.hpp"

#include "solver/common/atomic_file.hpp"
#include "solver/common/error.hpp"
#include "solver/common/output_directory.hpp"
#include "solver/membrane/polygon.hpp"
#include "solver/membrane/shape_file.hpp"
#include "solver/rbc/case_reader.hpp"
#include "solver/rbc/cell_measurement.hpp"
#include "solver/rbc/cell_placement.hpp"
#include "solver/rbc/checkpoint.hpp"
#include "solver/rbc/coupled_step.hpp"
#include "solver/rbc/run_output.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace rbc::coupled {
namespace {

std::atomic<int> stop_signal{0};
extern "C" void on_signal(int sig) { stop_signal = sig; }

/// Handlers for SIGTERM and SIGINT (checkpoint at the next refactorisation step, then exit
/// 128 + N), and both unblocked: a blocked mask is inherited through fork and exec, so a parent
/// that blocks SIGTERM (a supervisor reading signals through signalfd does) would otherwise
/// leave the run deaf to a batch system's SIGTERM until kill -9 loses everything since the last
/// checkpoint. Returns what was changed, for the log.
std::string install_stop_handlers() {
  std::string changed;
  sigset_t inherited, both;
  sigemptyset(&both);
  for (int sig : {SIGTERM, SIGINT}) {
    struct sigaction action{};
    action.sa_handler = on_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    struct sigaction before{};
    ::sigaction(sig, &action, &before);
    if (before.sa_handler == SIG_IGN) changed += " signal " + std::to_string(sig) + " was ignored;";
    sigaddset(&both, sig);
  }
  ::sigprocmask(SIG_UNBLOCK, &both, &inherited);
  for (int sig : {SIGTERM, SIGINT})
    if (sigismember(&inherited, sig) == 1) changed += " signal " + std::to_string(sig) + " was blocked;";
  return changed.empty() ? "" : "stop signals:" + changed + " both now caught and unblocked";
}

/// The run log: every line to run.log, and to the terminal.
class Log {
public:
  Log(const std::filesystem::path& file, bool append, std::ostream& terminal)
      : file_(file, append ? std::ios::app : std::ios::trunc), terminal_(terminal) {}
  void line(const std::string& text) {
    file_ << text << '\n';
    file_.flush();
    terminal_ << text << '\n';
    terminal_.flush();
  }

private:
  std::ofstream file_;
  std::ostream& terminal_;
};

/// Counts fluid particles on the wrong side of the membrane and beyond the walls.
struct SideCheck {
  int inner_outside = 0, plasma_inside = 0, beyond_walls = 0;
};
SideCheck check_sides(const CoupledState& s, const Eigen::Matrix2Xd& cell, const Channel& c) {
  SideCheck out;
  const Eigen::Vector2d centre = membrane::centroid(cell);
  for (int i = 0; i < s.particles.size(); ++i) {
    if (s.particles.type[static_cast<std::size_t>(i)] != mps::ParticleType::fluid) continue;
    const Eigen::Vector2d x = s.particles.position_m.col(i);
    const bool in = inside_periodic_cell(cell, centre, c.length_m, x);
    const bool inner = s.particles.phase[static_cast<std::size_t>(i)] == mps::Phase::inner;
    out.inner_outside += inner && !in;
    out.plasma_inside += !inner && in;
    // Through the wall: past the first row of wall particles (half a spacing beyond the plane).
    out.beyond_walls += x.y() < -0.5 * c.d0_m || x.y() > c.height_m + 0.5 * c.d0_m;
  }
  return out;
}

std::string sci(double v) {
  std::ostringstream os;
  os << std::setprecision(6) << v;
  return os.str();
}

std::string fixed(double v, int digits) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

} // namespace

const std::vector<std::string>& run_result_files() {
  static const std::vector<std::string> files{"angles.csv", "case.toml", "membrane.pvd", "fluid.pvd",
                                              checkpoint_file, "run.log"};
  return files;
}

std::uint64_t run_hash(const CaseParameters& p, const std::filesystem::path& shape_file) {
  const membrane::ShapeFile shape = membrane::read_shape_file(shape_file);
  std::uint64_t h = case_hash(p);
  auto mix = [&](double v) {
    const auto* b = reinterpret_cast<const unsigned char*>(&v);
    for (std::size_t k = 0; k < sizeof v; ++k) h = (h ^ b[k]) * 1099511628211ull;
  };
  for (Eigen::Index i = 0; i < shape.r_m.size(); ++i) mix(shape.r_m.data()[i]);
  for (Eigen::Index i = 0; i < shape.theta0_rad.size(); ++i) mix(shape.theta0_rad(i));
  return h;
}

int run_coupled(const RunOptions& o, std::ostream& terminal) {
  const CaseParameters& p = o.parameters;
  // ---- Everything that can fail on input, before anything is written. ----
  const membrane::ShapeFile shape = membrane::read_shape_file(o.shape_file);
  const Channel channel = make_channel(p);
  const MembraneModel model = make_membrane_model(p, shape);
  PlacementReport placement;
  CoupledState initial = place_cell(p, channel, shape, placement);
  const std::uint64_t hash = run_hash(p, o.shape_file);
  if (o.check_only) {
    // A sweep is checked case by case before it is queued (a cluster job that dies on its
    // input after hours in the queue is the cost this avoids).
    terminal << "rbc-run --check: case and shape accepted; " << placement.text() << '\n';
    return 0;
  }
  std::optional<Checkpoint> restart;
  if (o.restart_dir) restart = read_checkpoint(*o.restart_dir, hash);
  require(!restart || !restart->factors.pending || p.background_refactor_every_steps > 0, "--restart ",
          o.restart_dir ? o.restart_dir->string() : std::string(), ": the checkpoint holds a background "
          "factorisation, but background_refactor_every_steps is 0");
  const bool same_dir = o.restart_dir && std::filesystem::weakly_canonical(*o.restart_dir) ==
                                             std::filesystem::weakly_canonical(o.out_dir);
  prepare_output_directory(o.out_dir, run_result_files(), o.force || same_dir);
  if (restart && !same_dir) {
    // Continue in a new directory: bring the earlier results along.
    std::filesystem::copy_file(*o.restart_dir / "angles.csv", o.out_dir / "angles.csv",
                               std::filesystem::copy_options::overwrite_existing);
    for (const auto& entry : std::filesystem::directory_iterator(*o.restart_dir)) {
      const auto ext = entry.path().extension();
      if (ext == ".vtp" || ext == ".vtu")
        std::filesystem::copy_file(entry.path(), o.out_dir / entry.path().filename(),
                                   std::filesystem::copy_options::overwrite_existing);
    }
  }
  write_text_atomically(o.out_dir / "case.toml", effective_case_text(p));

  Log log(o.out_dir / "run.log", restart.has_value(), terminal);
  CoupledState s = restart ? restart->state : std::move(initial);
  long next_output = restart ? restart->next_output : 0;
  long next_checkpoint = restart ? restart->next_checkpoint : 1;
  RunOutput out(o.out_dir, restart.has_value(), restart ? restart->angles_bytes : 0,
                restart ? restart->snapshots : std::vector<Snapshot>{});
  CoupledStep step(p, channel, model);
  std::optional<PackingReport> packing;
  if (!restart && p.packing_iterations > 0) packing = step.pack(s, p.packing_iterations);
  if (restart) step.restore_factors(restart->factors, s.step);
  const double gamma_dot = std::abs(shear_rate_1_s(p));
  const double rate = gamma_dot > 0 ? gamma_dot : 1.0; // walls at rest: "gamma t" is t * 1 1/s
  log.line("rbc-run: Tsubota & Wada (2010) coupled MPS model; k_B = " + sci(model.bending.k_B_N) +
           " N, k_L = " + sci(model.stretch.k_L_N) + " N, shear rate = " + sci(gamma_dot) +
           " 1/s, case hash " + std::to_string(hash));
  log.line(placement.text());
  if (packing) log.line(packing->text());
  if (restart) log.line("restart from " + o.restart_dir->string() + " at step " + std::to_string(s.step));
  if (!out.writes_deformation())
    log.line("angles.csv was started without the taylor_deformation column: continued in that format");

  if (const std::string changed = install_stop_handlers(); !changed.empty()) log.line(changed);
  const bool tty = isatty(STDOUT_FILENO) == 1;
  const auto wall0 = std::chrono::steady_clock::now();
  auto last_progress = wall0;
  const long step0 = s.step;
  double step_ms_sum = 0, solve_ms_sum = 0;
  double largest_area_drift = 0; // |A/A0 - 1| over this attempt's steps, for the closing line

  auto measure = [&](const StepDiagnostics& d) {
    const Eigen::Matrix2Xd cell = s.membrane_positions(channel.length_m);
    const SideCheck side = check_sides(s, cell, channel);
    AngleRow row{s.time_s, s.time_s * rate, longitudinal_axis_angle(cell), marker_angle(cell, s.marker),
                 membrane::signed_area(cell), membrane::perimeter(cell),
                 membrane::energy(model.stretch, cell), membrane::energy(model.bending, cell),
                 side.inner_outside, side.plasma_inside, side.beyond_walls, d.min_pair_distance_m,
                 d.inner_density_mean_deviation, d.inner_density_max_deviation, d.transmural_pressure_Pa, d.dt_s,
                 taylor_deformation(cell)};
    out.append_angles(row);
    return std::pair{row, side};
  };
  auto checkpoint = [&]() {
    write_checkpoint(o.out_dir, Checkpoint{hash, s, next_output, next_checkpoint, out.angles_bytes(), out.snapshots(),
                                           step.factor_sources()});
  };
  if (!restart) {
    measure(StepDiagnostics{});
    out.write_snapshot(s, model, channel.length_m);
    next_output = 1;
  }

  while (s.time_s * rate < p.end_gamma_t * (1 - 1e-12) && (p.max_steps == 0 || s.step - step0 < p.max_steps)) {
    const double dt = step.time_step(s);
    StepDiagnostics d;
    try {
      d = step.advance(s, dt);
    } catch (const NumericalError& e) {
      log.line(std::string("numerical failure: ") + e.what());
      throw;
    }
    if (d.background_failed)
      log.line("step " + std::to_string(s.step - 1) + ": the factors made in the background would not factorise; "
               "the step factorised its own matrix");
    step_ms_sum += d.step_ms;
    solve_ms_sum += d.solve_ms;
    const auto [row, side] = measure(d);
    const double area_drift = row.area_m2 / s.area0_m2 - 1;
    largest_area_drift = std::max(largest_area_drift, std::abs(area_drift));
    if (s.time_s * rate >= next_output * p.output_every_gamma_t * (1 - 1e-12)) {
      out.write_snapshot(s, model, channel.length_m);
      ++next_output;
    }
    // Checkpoints only where the factors are renewed, so a restart repeats the same solves.
    const bool refactor_step = step.starts_factor_life(s.step);
    if (refactor_step && s.time_s * rate >= next_checkpoint * p.checkpoint_every_gamma_t * (1 - 1e-12)) {
      ++next_checkpoint;
      checkpoint();
    }
    const bool broken = side.inner_outside > 0 || side.plasma_inside > 0 || side.beyond_walls > 0 ||
                        std::abs(area_drift) > p.area_drift_bound;
    const auto now = std::chrono::steady_clock::now();
    const double wall_s = std::chrono::duration<double>(now - wall0).count();
    const double steps_per_s = static_cast<double>(s.step - step0) / std::max(wall_s, 1e-9);
    const double eta_s = (p.end_gamma_t - row.gamma_t) / rate / dt / std::max(steps_per_s, 1e-9);
    const std::string progress = "gamma_t " + fixed(row.gamma_t, 3) + "/" + fixed(p.end_gamma_t, 1) + "  step " +
                                 std::to_string(s.step) + "  dt " + sci(dt) + " s  " +
                                 fixed(steps_per_s, 2) + " steps/s  ETA " + fixed(eta_s, 0) + " s  area " +
                                 fixed(100 * area_drift, 3) + " %  P_tm " + fixed(row.transmural_pressure_Pa, 3) +
                                 " Pa  inner-out " + std::to_string(side.inner_outside) + "  solve " +
                                 fixed(d.solve_ms, 0) + " ms, " + std::to_string(d.iterations) + " it";
    if (std::chrono::duration<double>(now - last_progress).count() >= p.progress_every_s || broken) {
      last_progress = now;
      if (tty) terminal << '\r' << progress << "   " << std::flush;
      else log.line(progress);
    }
    if (broken) {
      out.write_snapshot(s, model, channel.length_m);
      log.line("stopped: " + std::to_string(side.inner_outside) + " inner particles outside the membrane, " +
               std::to_string(side.plasma_inside) + " plasma particles inside, " + std::to_string(side.beyond_walls) +
               " beyond the walls, area drift " + fixed(100 * area_drift, 3) + " % (area_drift_bound " +
               sci(100 * p.area_drift_bound) + " %) at step " + std::to_string(s.step));
      throw NumericalError("membrane or wall penetration / area loss at step " + std::to_string(s.step) +
                           " (gamma_t " + fixed(row.gamma_t, 3) + "); see run.log");
    }
    if (stop_signal != 0 && refactor_step) {
      checkpoint();
      log.line("signal " + std::to_string(stop_signal.load()) + ": checkpoint written at step " +
               std::to_string(s.step) + "; continue with --restart " + o.out_dir.string());
      return stop_signal.load();
    }
  }
  if (tty) terminal << '\n';
  checkpoint();
  const long steps = s.step - step0;
  log.line("done: " + std::to_string(steps) + " steps to gamma_t " + fixed(s.time_s * rate, 3) + " in " +
           fixed(std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(), 1) + " s; " +
           fixed(steps ? step_ms_sum / static_cast<double>(steps) : 0.0, 1) + " ms per step (" +
           fixed(steps ? solve_ms_sum / static_cast<double>(steps) : 0.0, 1) + " ms in the sparse solve), " +
           std::to_string(step.unknowns()) + " unknowns");
  // Every step was checked (a failed check stops the run above), so these held throughout.
  log.line("checks, steps of this attempt: largest area drift " + fixed(100 * largest_area_drift, 4) + " % of A0 (bound " +
           sci(100 * p.area_drift_bound) + " %); in every step all " + std::to_string(s.inner_count) +
           " inner particles inside the membrane, no plasma particle inside, no fluid particle beyond a wall");
  return 0;
}

} // namespace rbc::coupled
