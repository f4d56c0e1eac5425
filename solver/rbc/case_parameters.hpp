#pragma once
// Every input of a coupled run (rbc-run), declared once: the struct that carries the values and
// the table that names each key with its unit, default, valid range and meaning. The case file,
// `--set` overrides, `--help-keys` and the effective `case.toml` are all driven by that table.
#include <string>
#include <variant>
#include <vector>

namespace rbc::coupled {

/// The values of one case, SI units. Defaults are the paper's canonical case
/// (Tsubota & Wada 2010, Sec. II C: Ca_B = 1, alpha = 1, D = L = 20 µm, d0 = 0.4 µm,
/// u0 = 1e-2 m/s, rho = 1000 kg/m³, mu_out = 1 mPa s, mu' = 5).
struct CaseParameters {
  // Membrane (Secs. II A, II C, III C)
  double ca_b = 1.0;               ///< bending capillary number (mapped to k_B, see bending_constant_N)
  double k_b_N = 0.0;              ///< bending constant; 0 = derived from ca_b
  double kl_over_kb = 10.0;        ///< k_L : k_B (the paper: 10 : 1)
  double alpha = 1.0;              ///< natural-state nonuniformity, Eq. (5)
  std::string natural_state = "shape"; ///< "shape" (α·θ0 from the file) or "uniform"
  double theta0_uniform_rad = 0.0; ///< θ0 of every bending spring when natural_state = "uniform"
  double l_rbc_m = 10e-6;          ///< characteristic RBC length in Ca_B
  // Flow
  double wall_speed_m_s = 1.0e-2;  ///< u0; walls at ±u0
  double reynolds = 0.0;           ///< Re = rho u0 D / mu_out; 0 = derived from wall_speed_m_s
  double viscosity_ratio = 5.0;    ///< mu' = mu_in / mu_out
  double mu_out_Pa_s = 1.0e-3;
  double density_kg_m3 = 1000.0;
  double channel_height_m = 20e-6; ///< D, wall gap
  double channel_length_m = 20e-6; ///< L, periodic length
  // Discretisation
  double d0_m = 0.4e-6;
  long wall_layers = 4;
  double re_viscosity_over_d0 = 3.1;
  double re_pressure_over_d0 = 2.1;
  double safe_distance_over_d0 = 0.8;     ///< plasma lattice sites nearer the membrane stay empty
  double inner_min_distance_over_d0 = 0.5; ///< inner sites nearer the membrane are never used
  long packing_iterations = 300;          ///< initial particle packing sweeps (0 = off)
  double packing_shifting_beta = 0.1;     ///< shifting strength of those sweeps; 0 = shifting_beta
  double courant = 1.0;
  double dt_max_s = 4.0e-5;             ///< upper bound of the time step (walls at rest)
  // Coupled solve (see coupled_step.hpp)
  long refactor_every_steps = 10;
  long background_refactor_every_steps = 0; ///< 0: factorise on the solver's thread; N: on a second one
  std::string coupled_preconditioner = "block_triangular"; ///< GMRES preconditioner, block_preconditioner.hpp
  double schur_beta = 3.0;                                 ///< scale of the lumped Schur approximation
  bool deflate_uniform_pressure = true;                    ///< correct the Schur approximation's uniform mode
  std::string block_factor_ordering = "amd";               ///< fill-reducing ordering of its two factors
  std::string block_velocity_factor = "vector";            ///< how its velocity-block factor treats x and y
  std::string coupled_gmres = "right_preconditioned";      ///< GMRES variant of the coupled solve
  double coupled_gmres_tolerance = 1e-11;                  ///< GMRES stop (true or preconditioned residual)
  bool area_constraint = true;
  std::string spring_hessian = "gauss_newton"; ///< implicit spring stiffness, see implicit_springs.hpp
  double stabiliser_tau_over_viscous_time = 1.0; ///< tau in units of rho d0^2 / mu_out
  std::string pressure_gradient = "adjoint";   ///< momentum rows' pressure gradient, see coupled_step.hpp
  double pressure_gauge_compressibility = 2.5e-4;  ///< diagonal of the pressure rows, times mu_out
  double density_source_gamma = 0.02;
  double collision_distance_over_d0 = 0.8;
  double collision_restitution = 0.2;
  double shifting_beta = 0.0; ///< off, as in the paper; the tiers' model since session 27 (finding 22)
  double shifting_cap_over_d0 = 0.05;
  double shifting_reference_dt_s = 0.0; ///< > 0: beta and cap hold at this step, scaled by dt/it
  bool shifting_sees_membrane = true;
  std::string wall_velocity = "prescribed"; ///< what a wall or dummy particle lends the viscous term
  std::string viscous_pairs_across_membrane = "kept"; ///< plasma-inner pairs in the viscous term
  // Run control and output
  double end_gamma_t = 200.0;
  double output_every_gamma_t = 1.0;
  double checkpoint_every_gamma_t = 10.0;
  long max_steps = 0;              ///< 0 = no limit
  double progress_every_s = 2.0;
  double area_drift_bound = 0.01;  ///< the run stops with an error beyond this |A/A0 - 1|
};

/// What a key holds, for type checks and printing.
enum class KeyKind { real, integer, text, boolean };

/// One declared key of the case file.
struct KeyInfo {
  std::string name;
  std::string unit;
  KeyKind kind;
  std::variant<double CaseParameters::*, long CaseParameters::*, std::string CaseParameters::*,
               bool CaseParameters::*>
      member;
  double min = 0.0;        ///< valid range for real/integer keys
  double max = 0.0;
  bool min_open = false;   ///< true: min itself is invalid
  std::vector<std::string> choices; ///< valid values of text keys
  std::string default_note;         ///< replaces the printed default (e.g. "derived from ca_b")
  bool affects_state = true;        ///< part of the case hash that guards restarts
  std::string description;
  /// For a key added after checkpoints existed: the value (as the effective case file prints it)
  /// those checkpoints ran with. The key enters the case hash only when it has another value, so they
  /// stay resumable, and they stay refused under any other value even if the default changes.
  std::string unhashed_value{};
};

/// The table of every key, in the order they are printed.
const std::vector<KeyInfo>& case_keys();

/// The declared key of that name, or nullptr.
const KeyInfo* find_key(const std::string& name);

/// The declared key closest to `name` (edit distance), for "did you mean" messages.
std::string nearest_key(const std::string& name);

/// The table as text for `rbc-run --help-keys`.
std::string keys_help_text();

/// The value of key k in p as TOML text (strings quoted, booleans true/false), numbers with
/// `precision` significant digits.
std::string format_value(const KeyInfo& k, const CaseParameters& p, int precision);

// ---- Derived quantities ----

/// Shear rate γ̇ = 2 u0 / D [1/s] (Sec. II C).
double shear_rate_1_s(const CaseParameters& p);

/// Bending constant k_B [N]: k_b_N if given, else k_B = mu_out l_RBC² γ̇ / Ca_B. This is the
/// mapping that reproduces the paper's runs (k_B = 2e-11 N at Ca_B = 5 to 2e-9 N at Ca_B = 0.05,
/// γ̇ = 1000 1/s); the printed Ca_B = mu_out l_RBC² R_RBC γ̇ / (k_B l0) of Sec. II C, with
/// l0 = pi 6 um / 48 = 0.3927 um (the element length of the swollen 6 um circle, Appendix A), is
/// R_RBC/l0 = 20/pi = 6.366 times larger and does not give those values (data_ref/capillary_number.json).
double bending_constant_N(const CaseParameters& p);

/// Ca_B implied by a bending constant, the inverse of the above.
double capillary_number_from_k_b(const CaseParameters& p, double k_b_N);

/// Ca_B as printed in Sec. II C: mu_out l_RBC² R_RBC γ̇ / (k_B l0).
double printed_capillary_number(double mu_out_Pa_s, double l_rbc_m, double r_rbc_m,
                                double shear_rate_1_s, double k_b_N, double l0_m);

/// The per-step particle shift of a step dt: strength beta and largest shift [m]. With
/// shifting_reference_dt_s = 0 they are shifting_beta and shifting_cap_over_d0 d0 at every step, so
/// the shifting per unit time grows as dt falls; with a reference step both scale by
/// dt / shifting_reference_dt_s, which keeps the drift they impose per unit time fixed.
struct ShiftingStrength {
  double beta = 0.0;
  double cap_m = 0.0;
};
ShiftingStrength shifting_strength(const CaseParameters& p, double dt_s);

/// Shifting strength of the initial packing sweeps (not time steps, so never scaled):
/// packing_shifting_beta, or shifting_beta where that is 0, with the cap of shifting_cap_over_d0.
ShiftingStrength packing_shifting_strength(const CaseParameters& p);

/// Stretch constant k_L = (k_L/k_B) k_B [N].
double stretch_constant_N(const CaseParameters& p);

/// Inner-fluid viscosity mu_in = mu' mu_out.
double mu_in_Pa_s(const CaseParameters& p);

} // namespace rbc::coupled
