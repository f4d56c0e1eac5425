#pragma once
// Cell placement (Sec. II C, Fig. 1(c)): the shape polygon centred in the channel on a square
// lattice of spacing d0; lattice particles inside the membrane become inner fluid (mu_in),
// outside plasma (mu_out). Plasma sites closer than a safe distance to a membrane particle stay
// empty; the inner fluid takes as many sites as the cell's area holds, the farthest from the
// membrane (sites at equal distance together), so its mean number density starts near n0
// whatever the shape.
#include "solver/membrane/shape_file.hpp"
#include "solver/rbc/case_parameters.hpp"
#include "solver/rbc/coupled_state.hpp"

#include <string>

namespace rbc::coupled {

struct PlacementReport {
  int plasma = 0;
  int inner = 0;
  int membrane = 0;
  int wall = 0;            ///< wall particles with a pressure unknown
  int dummy = 0;           ///< deeper wall layers (number density and viscosity only)
  int removed = 0;         ///< lattice sites left empty next to the membrane
  double inner_share = 0;  ///< inner particles the cell's area holds, (A - P d0/2)/d0^2 (not rounded)
  double closest_fluid_to_membrane_m = 0.0;
  [[nodiscard]] std::string text() const;
};

/// Rows of pressure-carrying wall particles per wall; the remaining wall layers are dummies.
inline constexpr int pressure_wall_rows = 2;

/// The channel the case describes (sizes must be whole multiples of d0; InputError otherwise).
Channel make_channel(const CaseParameters& p);

/// The springs from the shape file and the case: l0_I = the file's own element lengths;
/// reference angle alpha*theta0_i ("shape") or theta0_uniform_rad ("uniform").
MembraneModel make_membrane_model(const CaseParameters& p, const membrane::ShapeFile& shape);

/// Builds the initial particles. Order: fluid and membrane particles first (the mobile
/// ones), then wall and dummy rows. InputError if the cell does not fit in the channel.
/// Membrane particles: density rho, viscosity the arithmetic mean of mu_in and mu_out — the
/// paper gives them "the averaged properties of the membrane and its neighbouring fluid", and
/// a membrane particle borders plasma on one side and inner fluid on the other.
CoupledState place_cell(const CaseParameters& p, const Channel& channel, const membrane::ShapeFile& shape,
                        PlacementReport& report);

/// The channel with no cell, for verifying the coupled step on plane flows: lattice fluid between
/// the walls, inner fluid (mu_in) below y = inner_below_y_m and plasma (mu_out) above, the same
/// wall rows as place_cell, every particle at rest but the walls.
CoupledState place_plain_channel(const CaseParameters& p, const Channel& channel, double inner_below_y_m);

} // namespace rbc::coupled
