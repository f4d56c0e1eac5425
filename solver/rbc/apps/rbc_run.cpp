// rbc-run: one red blood cell in shear flow, Tsubota & Wada, Phys. Rev. E 81, 011910 (2010).
//   rbc-run [CASE.toml] --shape shape.csv [--set key=value]... --out DIR [--force] [--restart DIR]
//   rbc-run [CASE.toml] --shape shape.csv [--set key=value]... --check
//   rbc-run --help-keys
// Exit status: 0 done (end_gamma_t reached), 2 bad input, 3 numerical failure, 1 other error,
// 128 + N stopped by signal N (SIGTERM, SIGINT) after writing a checkpoint.
#include "solver/common/error.hpp"
#include "solver/rbc/case_reader.hpp"
#include "solver/rbc/coupled_run.hpp"

#include <CLI/CLI.hpp>

#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"rbc-run: the coupled MPS model of one RBC in shear flow (Tsubota & Wada 2010)"};
  std::string case_file, shape_file, out_dir, restart_dir;
  std::vector<std::string> overrides;
  bool force = false, help_keys = false, check_only = false;
  app.add_option("case", case_file, "case file (TOML); defaults are the paper's canonical case");
  app.add_option("--shape", shape_file, "membrane shape (shape.csv from rbc-shape)");
  app.add_option("--set", overrides, "override one case key: --set key=value (repeatable)");
  app.add_option("--out", out_dir, "result directory");
  app.add_flag("--force", force, "overwrite earlier results in --out");
  app.add_option("--restart", restart_dir, "continue from the checkpoint in this run directory");
  app.add_flag("--check", check_only, "validate the case and shape and place the cell, then exit without writing");
  app.add_flag("--help-keys", help_keys, "list every case key with unit, default, range and meaning");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (help_keys) {
      std::cout << rbc::coupled::keys_help_text();
      return 0;
    }
    rbc::require(!shape_file.empty(), "--shape is required (the membrane shape, shape.csv)");
    rbc::require(check_only || !out_dir.empty(), "--out is required (the result directory)");
    rbc::coupled::RunOptions options;
    options.parameters = rbc::coupled::read_case(
        case_file.empty() ? std::nullopt : std::optional<std::filesystem::path>(case_file), overrides);
    options.shape_file = shape_file;
    options.out_dir = out_dir;
    options.force = force;
    options.check_only = check_only;
    if (!restart_dir.empty()) options.restart_dir = restart_dir;
    if (const int sig = rbc::coupled::run_coupled(options, std::cout); sig != 0) {
      // Not a success: whoever waits for the run (a shell, CTest, Snakemake, a batch job at its
      // time limit) must see that it ended before end_gamma_t. 128 + N as a shell reports a signal.
      std::cerr << "rbc-run: stopped by signal " << sig << " before end_gamma_t; checkpoint written, continue with"
                << " --restart " << out_dir << '\n';
      return 128 + sig;
    }
    return 0;
  } catch (const rbc::InputError& e) {
    std::cerr << "rbc-run: error: " << e.what() << '\n';
    return 2;
  } catch (const rbc::NumericalError& e) {
    std::cerr << "rbc-run: numerical failure: " << e.what() << '\n';
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "rbc-run: " << e.what() << '\n';
    return 1;
  }
}
