#include "solver/rbc/case_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numbers>
#include <sstream>

namespace rbc::coupled {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
using P = CaseParameters;

KeyInfo real(std::string name, std::string unit, double P::*m, double min, double max, bool min_open,
             std::string description, bool affects_state = true, std::string note = {}) {
  KeyInfo k{std::move(name), std::move(unit), KeyKind::real, m, min, max, min_open, {}, std::move(note),
            affects_state, std::move(description)};
  return k;
}
/// A text key of the solver that a run's state depends on, one of `choices`; `unhashed` as in KeyInfo.
KeyInfo solver_choice(std::string name, std::string P::*m, std::vector<std::string> choices, std::string description,
                      std::string unhashed) {
  KeyInfo k{std::move(name), "-", KeyKind::text, m, 0, 0, false, std::move(choices), {}, true, std::move(description)};
  k.unhashed_value = std::move(unhashed);
  return k;
}
KeyInfo integer(std::string name, std::string unit, long P::*m, double min, double max,
                std::string description, bool affects_state = true) {
  return KeyInfo{std::move(name), std::move(unit), KeyKind::integer, m, min, max, false, {}, {},
                 affects_state, std::move(description)};
}

std::vector<KeyInfo> make_table() {
  std::vector<KeyInfo> t;
  // Membrane
  t.push_back(real("ca_b", "1", &P::ca_b, 0.0, 1e6, true,
                   "bending capillary number Ca_B; k_B = mu_out*l_rbc_m^2*shear_rate/Ca_B (the mapping that "
                   "reproduces the paper's k_B = 2e-11..2e-9 N for Ca_B = 5..0.05; the Sec. II C formula "
                   "with R_RBC/l0 does not). Exclusive with k_b_N"));
  t.push_back(real("k_b_N", "N", &P::k_b_N, 0.0, 1.0, true,
                   "bending spring constant k_B of Eqs. (2)/(5); exclusive with ca_b", true,
                   "derived from ca_b"));
  t.push_back(real("kl_over_kb", "1", &P::kl_over_kb, 0.0, 1e6, true,
                   "stretch/bending constant ratio k_L/k_B (paper: 10)"));
  t.push_back(real("alpha", "1", &P::alpha, 0.0, 100.0, false,
                   "natural-state nonuniformity alpha of Eq. (5): reference angles alpha*theta0"));
  t.push_back(KeyInfo{"natural_state", "-", KeyKind::text, &P::natural_state, 0, 0, false,
                      {"shape", "uniform"}, {}, true,
                      "\"shape\": theta0 from the shape file (times alpha); \"uniform\": theta0_uniform_rad "
                      "for every bending spring"});
  t.push_back(real("theta0_uniform_rad", "rad", &P::theta0_uniform_rad, -std::numbers::pi, std::numbers::pi,
                   true, "reference angle of every bending spring when natural_state = \"uniform\" "
                         "(0, or 2*pi/N for a circle); alpha is not applied"));
  t.push_back(real("l_rbc_m", "m", &P::l_rbc_m, 0.0, 1.0, true,
                   "characteristic RBC length l_RBC in Ca_B (paper: 10 um)"));
  // Flow
  t.push_back(real("wall_speed_m_s", "m/s", &P::wall_speed_m_s, 0.0, 100.0, false,
                   "wall speed u0 (walls at +-u0, shear rate 2*u0/D); exclusive with reynolds"));
  t.push_back(real("reynolds", "1", &P::reynolds, 0.0, 1e3, true,
                   "Re = density*u0*D/mu_out, sets u0; exclusive with wall_speed_m_s", true,
                   "derived from wall_speed_m_s"));
  t.push_back(real("viscosity_ratio", "1", &P::viscosity_ratio, 0.0, 1e4, true,
                   "mu' = mu_in/mu_out (paper: 5)"));
  t.push_back(real("mu_out_Pa_s", "Pa s", &P::mu_out_Pa_s, 0.0, 1e3, true, "plasma viscosity mu_out"));
  t.push_back(real("density_kg_m3", "kg/m^3", &P::density_kg_m3, 0.0, 1e5, true,
                   "density rho of plasma and inner fluid"));
  t.push_back(real("channel_height_m", "m", &P::channel_height_m, 0.0, 1.0, true, "wall gap D"));
  t.push_back(real("channel_length_m", "m", &P::channel_length_m, 0.0, 1.0, true,
                   "periodic channel length L"));
  // Discretisation
  t.push_back(real("d0_m", "m", &P::d0_m, 0.0, 1e-2, true, "particle spacing d0"));
  t.push_back(integer("wall_layers", "1", &P::wall_layers, 3, 10,
                      "particle layers per wall (>= r_e/d0 so wall neighbourhoods are complete)"));
  t.push_back(real("re_viscosity_over_d0", "1", &P::re_viscosity_over_d0, 1.5, 4.5, false,
                   "influence radius of the viscous Laplacian / d0"));
  t.push_back(real("re_pressure_over_d0", "1", &P::re_pressure_over_d0, 1.5, 4.5, false,
                   "influence radius of number density, gradient and pressure Laplacian / d0"));
  t.push_back(real("safe_distance_over_d0", "1", &P::safe_distance_over_d0, 0.0, 1.0, false,
                   "plasma lattice sites closer than this many d0 to a membrane particle stay empty. For the "
                   "biconcave cell at d0 = 0.4 um, 0.8 leaves the packed plasma within 1.2 d0 of the membrane "
                   "near n0 (mean -1.4 %); 0.6 left it at +0.8 % and held the stiff cell (alpha = 1, "
                   "Ca_B = 0.05) from tumbling"));
  t.push_back(real("inner_min_distance_over_d0", "1", &P::inner_min_distance_over_d0, 0.0, 1.0, false,
                   "the inner fluid takes its area's share of lattice sites, (A - P d0/2)/d0^2 with A and P "
                   "the shape polygon's enclosed area and perimeter (the membrane's line counts as a band d0 "
                   "wide), the sites farthest from the membrane first, sites at equal distance together, none "
                   "closer than this many d0 (if too few clear it, all that do are used and the log warns). A "
                   "fixed cut gives a shape-dependent count: 104 for the biconcave cell at 0.6 d0 (share "
                   "99.8; mean n +4.4 % after packing), 64 for an ellipse of semi-axes 3.8 and 1.3 um at "
                   "0.8 d0 (share 75.5), both at d0 = 0.4 um"));
  t.push_back(integer("packing_iterations", "1", &P::packing_iterations, 0, 1e5,
                      "sweeps of initial particle packing (shifting with the membrane and walls frozen, no "
                      "particle allowed across the membrane) before t = 0, so the run starts from a relaxed "
                      "number density instead of the gaps the safe-distance removal leaves (0 = off)"));
  t.push_back(real("packing_shifting_beta", "1", &P::packing_shifting_beta, 0.0, 1.0, false,
                   "shifting strength beta of the initial packing sweeps, 0 = that of shifting_beta (the only "
                   "choice before this key: a run with another shifting_beta then also starts from another "
                   "packing; set it to compare shifting rates from one initial state). The default 0.1 with "
                   "shifting_beta = 0 packs as the runs made before 2026-12-23 did, with shifting_beta = 0.1"));
  // added on 2026-12-22, after the archived runs' checkpoints: at its value of then (0) it stays out of
  // the hash; the default became 0.1 on 2026-12-23, so a default run hashes it
  CaseParameters before_the_key;
  before_the_key.packing_shifting_beta = 0.0;
  t.back().unhashed_value = format_value(t.back(), before_the_key, 17);
  t.push_back(real("courant", "1", &P::courant, 0.0, 2.0, true,
                   "time step = courant*d0/max(u0, max speed), at most dt_max_s"));
  t.push_back(real("dt_max_s", "s", &P::dt_max_s, 0.0, 1.0, true,
                   "largest time step (the Courant-1 step of the canonical case is 4e-5 s; bounds the "
                   "step when the walls are at rest)"));
  // Coupled solve
  t.push_back(integer("refactor_every_steps", "1", &P::refactor_every_steps, 1, 1000,
                      "steps between factorisations of the coupled solve's preconditioner (see "
                      "coupled_preconditioner); in between GMRES uses the last factors (and refactors if it "
                      "does not converge); unused when background_refactor_every_steps > 0"));
  t.push_back(integer("background_refactor_every_steps", "1", &P::background_refactor_every_steps, 0, 1000,
                      "0: factorise the block preconditioner on the solver's thread every refactor_every_steps "
                      "steps. N >= 1: factorise it on a second thread every N steps, from the step's state with "
                      "the mobile particles advanced N steps by their velocities, and use those factors N steps "
                      "later, for N steps (background_factorisation.hpp). N = 3: the canonical run alone on two "
                      "cores takes 23 % less time (134.7 against 175.3 s); two runs at once on two cores take 28 % "
                      "more, so leave it 0 in sweeps (solver/rbc/BENCHMARKS.md). Results are bitwise reproducible "
                      "for a given value, and differ at roundoff level between values"));
  t.back().unhashed_value = format_value(t.back(), CaseParameters{}, 17); // 0; added on 2026-12-22, after the archived runs' checkpoints
  t.push_back(KeyInfo{"coupled_preconditioner", "-", KeyKind::text, &P::coupled_preconditioner, 0, 0, false,
                      {"ldlt", "block_triangular"}, {}, true,
                      "GMRES preconditioner of the coupled solve: \"block_triangular\" (kept LL^T factors of the "
                      "velocity block and of a lumped Schur complement, block_preconditioner.hpp; falls back to "
                      "\"ldlt\" if it does not converge) or \"ldlt\" (a kept sparse LDL^T factor of the whole "
                      "system; 2.4-2.6x slower per step idle, 1.75x with two runs at once: solver/rbc/BENCHMARKS.md)"});
  t.push_back(real("schur_beta", "1", &P::schur_beta, 0.0, 1e3, true,
                   "scale beta of the lumped Schur approximation C + beta diag(B diag(A)^-1 B^T) of "
                   "coupled_preconditioner = \"block_triangular\""));
  t.push_back(KeyInfo{"deflate_uniform_pressure", "-", KeyKind::boolean, &P::deflate_uniform_pressure, 0, 0, false,
                      {}, {}, true,
                      "correct the lumped Schur approximation of coupled_preconditioner = \"block_triangular\" in "
                      "the one mode it gets wrong, a uniform pressure (by ~300x: block_preconditioner.hpp), at one "
                      "velocity-block solve per factorisation: 20 % fewer GMRES iterations in the canonical case. "
                      "It changes the iterates, not the system solved; false is the archived runs' solver"});
  t.back().unhashed_value = "false"; // added on 2026-12-22, after the archived runs' checkpoints
  // The unhashed values: these keys were added after the archived runs' checkpoints (2026-12-22, -22, -24).
  t.push_back(solver_choice("block_factor_ordering", &P::block_factor_ordering, {"amd", "metis"},
                            "fill-reducing ordering of the velocity-block and Schur factors of coupled_preconditioner = "
                            "\"block_triangular\": \"amd\" (analysis 9x cheaper than METIS's at the paper's resolution, "
                            "same factor; at x4 particles METIS's 7 % faster solve outweighs that) or \"metis\" (the "
                            "archived runs' solver): solver/rbc/BENCHMARKS.md",
                            "\"metis\""));
  t.push_back(solver_choice("block_velocity_factor", &P::block_velocity_factor, {"vector", "scalar"},
                            "velocity-block factor of coupled_preconditioner = \"block_triangular\": \"vector\" (one "
                            "sparse LL^T of the whole block, both components) or \"scalar\" (one LL^T of the scalar "
                            "viscous operator that x and y share, for both at once, and the membrane particles, whose "
                            "springs couple x and y, eliminated through a dense Schur complement: the same solve to "
                            "roundoff, 37 % cheaper to make and 12 % to apply in the canonical case; "
                            "velocity_block_factor.hpp). \"vector\" is the archived runs' solver",
                            "\"vector\""));
  t.push_back(solver_choice("coupled_gmres", &P::coupled_gmres, {"right_preconditioned", "left_preconditioned"},
                            "GMRES of the coupled solve: \"right_preconditioned\" (Eigen's DGMRES without deflated "
                            "restarts, started from the step's initial velocities and pressures; it stops on the true "
                            "residual, ||b - M x|| <= coupled_gmres_tolerance ||b||) or \"left_preconditioned\" "
                            "(Eigen's GMRES from zero, stopping on ||P^-1 r|| <= tol ||P^-1 b||; the archived runs' "
                            "solver). In the canonical case the right-preconditioned one needs 12 % fewer "
                            "preconditioner applications and leaves a true residual 13x smaller on average: "
                            "solver/rbc/BENCHMARKS.md",
                            "\"left_preconditioned\""));
  t.push_back(real("coupled_gmres_tolerance", "1", &P::coupled_gmres_tolerance, 0.0, 1e-6, true,
                   "relative tolerance of the coupled velocity-pressure solve's GMRES (coupled_gmres): on the true "
                   "residual with \"right_preconditioned\", on the preconditioned one with \"left_preconditioned\"; "
                   "either way the true residual must also fall below 1e-6 ||b||, or the factors are renewed. "
                   "1e-11 is the accuracy of the sparse direct solve of the same system (~3e-11 true residual). "
                   "Left-preconditioned with the deflated block preconditioner (deflate_uniform_pressure), the true "
                   "residual reaches 7e-10 in the canonical case and 5e-8 at mu' = 0.5 (<= 5e-9 at 1e-12). Costs "
                   "per step: solver/rbc/BENCHMARKS.md"));
  t.back().unhashed_value = format_value(t.back(), CaseParameters{}, 17); // added on 2026-12-21, after the archived runs
  t.push_back(KeyInfo{"area_constraint", "-", KeyKind::boolean, &P::area_constraint, 0, 0, false, {}, {}, true,
                      "add the enclosed-area row to the velocity-pressure solve (its multiplier is the "
                      "transmural pressure)"});
  t.push_back(KeyInfo{"spring_hessian", "-", KeyKind::text, &P::spring_hessian, 0, 0, false,
                      {"gauss_newton", "psd_full"}, {}, true,
                      "implicit spring stiffness: \"gauss_newton\" (the PSD Gauss-Newton parts of the stretch and "
                      "bending Hessians; leave rigid rotation free) or \"psd_full\" (PSD-projected full Hessians; "
                      "lock the rotation of stiff, stressed cells)"});
  t.push_back(real("stabiliser_tau_over_viscous_time", "1", &P::stabiliser_tau_over_viscous_time, 0.0, 1e3, false,
                   "pressure-Laplacian stabiliser tau of the monolithic solve, C = -(tau/rho) L_p, in units of "
                   "the viscous time of one spacing rho*d0^2/mu_out (Brezzi-Pitkaranta scaling: independent of "
                   "the time step, so runs at equal Re and Ca_B are similar; 1 is the former tau = 0.004 dt at "
                   "the canonical dt = 4e-5 s)"));
  t.push_back(KeyInfo{"pressure_gradient", "-", KeyKind::text, &P::pressure_gradient, 0, 0, false,
                      {"adjoint", "difference", "difference_min", "adjoint_membrane_difference"}, {}, true,
                      "pressure gradient of the momentum rows: \"adjoint\" (-D^T, the adjoint of the divergence "
                      "rows, g (p_i + p_j) per pair: the system is symmetric, and a uniform pressure pushes on the "
                      "membrane and the walls, so the pressure level acts on the cell: see "
                      "pressure_gauge_compressibility) or \"difference\" (Koshizuka & Oka's g (p_j - p_i), the "
                      "paper's MPS gradient: the level acts nowhere, but without the sum form's repulsion the inner "
                      "fluid's number density drifts by +3-4 % under shear, beyond the verification bound; GMRES "
                      "solves the unsymmetric system) or \"difference_min\" (Koshizuka, Nobe & Oka's g (p_j - p^_i), p^_i the "
                      "lowest pressure among the particle and its same-phase neighbours at the last step: the "
                      "difference form with a short-range repulsion, which still leaves the inner fluid +2 % "
                      "compressed) or \"adjoint_membrane_difference\" (the adjoint in the fluid's rows, the difference form in the "
                      "membrane's: the fluid keeps the level's repulsion, the membrane feels pressure differences "
                      "only; uniform cell Phi_LA 0.132 pi, gammaT_Mem 70, and alpha = 1 tumbling at Ca_B = 1). reproduction/report/full/studies/README.md, findings 12 to 14"});
  t.push_back(real("pressure_gauge_compressibility", "1", &P::pressure_gauge_compressibility, 0.0, 1.0, false,
                   "diagonal compressibility epsilon on every pressure row, in units of 1/mu_out: it fixes the "
                   "pressure level of this closed domain. With pressure_gradient = \"adjoint\" that level pushes "
                   "on the cell and the motion depends on it (finding 12): 2.5e-4 is the former 1e-6 dt/(rho d0^2) at "
                   "the canonical dt = 4e-5 s, the value of the archived runs at Re = 0.2 (that form made the "
                   "motion depend on Re); 1e-8 and below, the limit in which the level is set by the discrete "
                   "system alone, held alpha = 1 cells at Ca_B = 0.5 and 0.05 from tumbling. The default's level is "
                   "~8.5 Pa; 0.025 with shifting_beta = 0.3 keeps it below 1 Pa and gives the uniform cell "
                   "Phi_LA 0.098-0.111 pi (paper 0.11 pi) and the paper's tumbling at Ca_B = 0.95 (and at 1), with a shorter membrane period, but not the inner "
                   "density bound while the cell tumbles (finding 13)"));
  t.push_back(real("density_source_gamma", "1", &P::density_source_gamma, 0.0, 1.0, false,
                   "density-drift source gamma*(n-n0)/(n0*dt) of the continuity row"));
  t.push_back(real("collision_distance_over_d0", "1", &P::collision_distance_over_d0, 0.0, 1.0, false,
                   "pairs closer than this lose part of their approach velocity (0 = off)"));
  t.push_back(real("collision_restitution", "1", &P::collision_restitution, 0.0, 1.0, false,
                   "fraction of the approach velocity kept in a collision"));
  t.push_back(real("shifting_beta", "1", &P::shifting_beta, 0.0, 1.0, false,
                   "particle-shifting strength beta for fluid particles during the run (0 = off, the default: the "
                   "paper has no shifting; 0.1 was the default before 2026-12-23). The tumbling period grows with it: alpha = 1, Ca_B = 0.5 tumbles with gammaT_LA 65, 77 and "
                   "87-88 at 0, 0.05 and 0.1, while the oscillating cells move by 2-4 % (studies README, finding 22)"));
  t.push_back(real("shifting_cap_over_d0", "1", &P::shifting_cap_over_d0, 0.0, 0.5, false,
                   "largest shift per step / d0 (at shifting_reference_dt_s if that is set)"));
  t.push_back(real("shifting_reference_dt_s", "s", &P::shifting_reference_dt_s, 0.0, 1.0, false,
                   "0: shifting_beta and shifting_cap_over_d0 act per step, so halving the step doubles the "
                   "shifting per unit time. > 0: they are the values at this step, and a step dt uses them times "
                   "dt/shifting_reference_dt_s, a shifting rate per unit time independent of the step (4e-5 s "
                   "keeps the canonical Courant-1 run unchanged to roundoff). The tumbling period follows that rate (studies "
                   "README, findings 21 and 22)"));
  t.back().unhashed_value = format_value(t.back(), CaseParameters{}, 17); // 0; added on 2026-12-22, after the archived runs' checkpoints
  t.push_back(KeyInfo{"shifting_sees_membrane", "-", KeyKind::boolean, &P::shifting_sees_membrane, 0, 0, false, {},
                      {}, true,
                      "whether membrane particles count as neighbours in the shifting sum. true keeps fluid off "
                      "the membrane (false let 2 inner particles out by gamma_t = 2.1 at Ca_B = 0.05), but it "
                      "also retards the rotation of a stiff cell"});
  t.push_back(KeyInfo{"wall_velocity", "-", KeyKind::text, &P::wall_velocity, 0, 0, false,
                      {"prescribed", "no_slip_extrapolated"}, {}, true,
                      "velocity a wall or dummy particle lends the viscous term of its fluid partner: "
                      "\"prescribed\" (every wall layer at the wall speed, the archived full tier's model: the "
                      "effective no-slip plane then lies beyond the wall plane, and plane Couette flow has a bulk "
                      "shear rate 2.8 % under 2 u0/D at d0 = 0.4 um, 2.1 % at 0.2985 um and 1.4 % at 0.2 um, "
                      "measured with the pressure level held quiet: verification/coupled/README.md) or "
                      "\"no_slip_extrapolated\" (Morris, Fox & Zhu, JCP 136:214, 1997, per pair, as the MPS "
                      "core's verified predictor: plane Couette within 0.06 %)"});
  t.back().unhashed_value = "\"prescribed\""; // added on 2026-12-21, after the archived runs' checkpoints
  t.push_back(KeyInfo{"viscous_pairs_across_membrane", "-", KeyKind::text, &P::viscous_pairs_across_membrane, 0, 0,
                      false, {"kept", "dropped"}, {}, true,
                      "whether a plasma and an inner-fluid particle within the viscous radius couple directly in "
                      "the viscous term, through the one-particle-thick membrane: \"kept\" (the archived full "
                      "tier's model; the pair takes the harmonic-mean viscosity) or \"dropped\" (the fluids exchange "
                      "viscous momentum only through the membrane particles; the stencils next to the membrane are "
                      "not renormalised). Dropping them shortens the membrane periods by 5-7 % (studies finding 17)"});
  t.back().unhashed_value = "\"kept\""; // added on 2026-12-22, after the archived runs' checkpoints
  // Run control
  t.push_back(real("end_gamma_t", "1", &P::end_gamma_t, 0.0, 1e7, true, "end of the run in shear strain gamma*t",
                   false));
  t.push_back(real("output_every_gamma_t", "1", &P::output_every_gamma_t, 0.0, 1e7, true,
                   "interval of VTK output in gamma*t (angles.csv is written every step)", false));
  t.push_back(real("checkpoint_every_gamma_t", "1", &P::checkpoint_every_gamma_t, 0.0, 1e7, true,
                   "interval of checkpoints in gamma*t", false));
  t.push_back(integer("max_steps", "1", &P::max_steps, 0, 1e12, "stop after this many steps (0 = no limit)",
                      false));
  t.push_back(real("progress_every_s", "s", &P::progress_every_s, 0.0, 1e6, true,
                   "wall-clock interval of progress lines", false));
  t.push_back(real("area_drift_bound", "1", &P::area_drift_bound, 0.0, 1.0, true,
                   "the run stops with an error when the enclosed area leaves A0 by more than this fraction "
                   "(|A/A0 - 1|), as when a fluid particle crosses the membrane; 0.01 is the bound of the "
                   "coupled verification tests; the largest drift of an archived run is 0.0014",
                   false));
  return t;
}

std::string format_default(const KeyInfo& k) {
  if (!k.default_note.empty()) return k.default_note;
  return format_value(k, CaseParameters{}, 6);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0u : 1u)});
      diag = up;
    }
  }
  return row[b.size()];
}

} // namespace

std::string format_value(const KeyInfo& k, const CaseParameters& p, int precision) {
  std::ostringstream os;
  os << std::setprecision(precision);
  std::visit([&](auto m) {
    using T = std::decay_t<decltype(p.*m)>;
    if constexpr (std::is_same_v<T, std::string>) os << '"' << p.*m << '"';
    else if constexpr (std::is_same_v<T, bool>) os << (p.*m ? "true" : "false");
    else os << p.*m;
  }, k.member);
  return os.str();
}

const std::vector<KeyInfo>& case_keys() {
  static const std::vector<KeyInfo> table = make_table();
  return table;
}

const KeyInfo* find_key(const std::string& name) {
  for (const auto& k : case_keys())
    if (k.name == name) return &k;
  return nullptr;
}

std::string nearest_key(const std::string& name) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& k : case_keys()) {
    const std::size_t d = edit_distance(name, k.name);
    if (d < best_d) best_d = d, best = k.name;
  }
  return best;
}

std::string keys_help_text() {
  std::ostringstream os;
  os << "Case keys (TOML top-level keys, or --set key=value). SI units.\n\n";
  for (const auto& k : case_keys()) {
    os << "  " << k.name << "  [" << k.unit << "]  default: " << format_default(k);
    if (k.kind == KeyKind::real || k.kind == KeyKind::integer)
      os << "  range: " << (k.min_open ? "(" : "[") << k.min << ", " << k.max << "]";
    if (k.kind == KeyKind::text) {
      os << "  one of:";
      for (const auto& c : k.choices) os << " \"" << c << '"';
    }
    if (k.kind == KeyKind::boolean) os << "  true|false";
    os << "\n      " << k.description << "\n";
  }
  return os.str();
}

double shear_rate_1_s(const CaseParameters& p) { return 2.0 * p.wall_speed_m_s / p.channel_height_m; }

double bending_constant_N(const CaseParameters& p) {
  if (p.k_b_N > 0.0) return p.k_b_N;
  return p.mu_out_Pa_s * p.l_rbc_m * p.l_rbc_m * shear_rate_1_s(p) / p.ca_b;
}

double capillary_number_from_k_b(const CaseParameters& p, double k_b_N) {
  return p.mu_out_Pa_s * p.l_rbc_m * p.l_rbc_m * shear_rate_1_s(p) / k_b_N;
}

double printed_capillary_number(double mu_out_Pa_s, double l_rbc_m, double r_rbc_m, double shear_rate_1_s,
                                double k_b_N, double l0_m) {
  return mu_out_Pa_s * l_rbc_m * l_rbc_m * r_rbc_m * shear_rate_1_s / (k_b_N * l0_m);
}

ShiftingStrength shifting_strength(const CaseParameters& p, double dt_s) {
  const double scale = p.shifting_reference_dt_s > 0.0 ? dt_s / p.shifting_reference_dt_s : 1.0;
  return {p.shifting_beta * scale, p.shifting_cap_over_d0 * p.d0_m * scale};
}

ShiftingStrength packing_shifting_strength(const CaseParameters& p) {
  return {p.packing_shifting_beta > 0.0 ? p.packing_shifting_beta : p.shifting_beta, p.shifting_cap_over_d0 * p.d0_m};
}

double stretch_constant_N(const CaseParameters& p) { return p.kl_over_kb * bending_constant_N(p); }

double mu_in_Pa_s(const CaseParameters& p) { return p.viscosity_ratio * p.mu_out_Pa_s; }

} // namespace rbc::coupled
