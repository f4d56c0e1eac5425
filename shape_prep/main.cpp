// rbc-shape: the initial biconcave RBC of Tsubota & Wada (2010), Appendix A.
//   rbc-shape --out DIR [--diameter-m D] [--n N] [--area-fraction F] [--kl-kb R] [--ka-kb R]
//             [--tolerance T] [--max-steps S] [--perturbation E] [--force]
#include "shape_prep/shape_preparation.hpp"
#include "solver/common/error.hpp"
#include "solver/common/output_directory.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>

int main(int argc, char** argv) {
  using namespace rbc::shape_prep;
  ShapeParameters p;
  std::string out_dir;
  bool force = false;

  CLI::App app{"Appendix A shape-change simulation: shrink a swollen circular RBC to its biconcave shape "
               "and write shape.csv, shape.vtp, shape.json"};
  app.add_option("--out", out_dir, "output directory")->required();
  app.add_option("--diameter-m", p.diameter_m, "diameter of the swollen circular cell [m]")->capture_default_str();
  app.add_option("--n", p.n_particles, "number of membrane particles")->capture_default_str();
  app.add_option("--area-fraction", p.area_fraction, "target area / area of the swollen cell, in (0,1)")
      ->capture_default_str();
  app.add_option("--kl-kb", p.kl_over_kb, "k_L / k_B")->capture_default_str();
  app.add_option("--ka-kb", p.ka_over_kb, "k_A / k_B")->capture_default_str();
  app.add_option("--tolerance", p.tolerance, "stop when max |F_i| < tolerance * k_B/l0")->capture_default_str();
  app.add_option("--max-steps", p.max_steps, "damped-dynamics step limit")->capture_default_str();
  app.add_option("--perturbation", p.perturbation, "amplitude eps of the initial r = R(1 + eps cos 2phi)")
      ->capture_default_str();
  app.add_flag("--force", force, "overwrite existing results in --out");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "rbc-shape: " << e.what() << "\n";
    return 2;
  }

  try {
    p.validate();                                                  // before anything touches the disk
    rbc::prepare_output_directory(out_dir, shape_result_files, force, "--out");
    const PreparedShape result = ShapePreparation(p).run(out_dir);
    const auto& r = result.report;
    const auto& m = r.metrics;
    std::printf("damped dynamics: %s after %ld steps, residual %.3e (k_B/l0)\n", r.damped.stop_reason.c_str(),
                r.damped.steps, r.damped.residual);
    std::printf("GSL bfgs2:       %s after %ld iterations, residual %.3e (k_B/l0)\n", r.bfgs2.stop_reason.c_str(),
                r.bfgs2.steps, r.bfgs2.residual);
    std::printf("methods differ by %.3e l0 (max vertex distance after rigid alignment and a shift of %.4f particles "
                "along the membrane; %.3e l0 without the shift)\n",
                r.methods.max_vertex_difference_m / r.l0_m, r.methods.sliding_shift_particles,
                r.methods.rigid_only_difference_m / r.l0_m);
    std::printf("length %.4f um, concave thickness %.4f um, theta0 in [%.4f, %.4f] pi, area %.4f, perimeter %.4f\n",
                m.length_m * 1e6, m.concave_thickness_m * 1e6, m.theta0_min_rad / M_PI, m.theta0_max_rad / M_PI,
                m.area_ratio, m.perimeter_ratio);
    return 0;
  } catch (const rbc::InputError& e) {
    std::cerr << "rbc-shape: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rbc-shape: error: " << e.what() << "\n";
    return 1;
  }
}
