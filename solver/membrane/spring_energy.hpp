#pragma once
// Spring model of the elastic membrane, Tsubota & Wada, PRE 81, 011910 (2010), Sec. II A,
// and the area penalty of their Appendix A. Energies per unit thickness [N·m / m = N].
//
// Every term gives its energy, its gradient (the force is F_i = −∂W/∂r_i, Eq. 3) and, for the
// implicit treatment in the coupled solver, its Hessian projected onto positive
// semi-definite blocks so that an implicit step with it stays stable.
#include "solver/membrane/polygon.hpp"

#include <Eigen/Sparse>

#include <vector>

namespace rbc::membrane {

/// Stretch/compression springs, Eq. (1): E_L = k_L/2 Σ_I ((l_I − l0_I)/l0_I)².
/// `l0_m` holds one reference length per element (uniform in the paper).
struct StretchSprings {
  double k_L_N = 0.0;
  Eigen::VectorXd l0_m;
};

/// Bending springs, Eq. (2) and, with α, Eq. (5): E_B = k_B/2 Σ_I tan²((θ_I − α θ0_I)/2).
/// `reference_angle_rad` holds α·θ0_I per particle (the caller applies α).
struct BendingSprings {
  double k_B_N = 0.0;
  Eigen::VectorXd reference_angle_rad;
};

/// Area penalty, Eq. (A3): Γ_A = k_A/2 ((s − s0)/s0)².
struct AreaPenalty {
  double k_A_N = 0.0;
  double s0_m2 = 0.0;
};

double energy(const StretchSprings& springs, const Points& r);
double energy(const BendingSprings& springs, const Points& r);
double energy(const AreaPenalty& penalty, const Points& r);

/// Adds ∂E/∂r to `gradient` (2xN, same layout as r). The force is minus this.
void add_gradient(const StretchSprings& springs, const Points& r, Points& gradient);
void add_gradient(const BendingSprings& springs, const Points& r, Points& gradient);
void add_gradient(const AreaPenalty& penalty, const Points& r, Points& gradient);

/// Adds the PSD-projected Hessian ∂²E/∂r² (2N x 2N, unknown 2i+d for particle i, axis d) as
/// triplets offset by `offset` rows/columns, for assembly into a larger implicit system.
void add_psd_hessian(const StretchSprings& springs, const Points& r,
                     std::vector<Eigen::Triplet<double>>& triplets, int offset = 0, double scale = 1.0);
void add_psd_hessian(const BendingSprings& springs, const Points& r,
                     std::vector<Eigen::Triplet<double>>& triplets, int offset = 0, double scale = 1.0);

/// The exact (unprojected) Hessians, same layout as add_psd_hessian: for tests and for
/// callers that do their own stabilisation.
void add_hessian(const StretchSprings& springs, const Points& r, std::vector<Eigen::Triplet<double>>& triplets,
                 int offset = 0, double scale = 1.0);
void add_hessian(const BendingSprings& springs, const Points& r, std::vector<Eigen::Triplet<double>>& triplets,
                 int offset = 0, double scale = 1.0);
/// Exact dense Hessian (2N x 2N) of the area penalty: k_A/s0² ∇s∇sᵀ + k_A (s−s0)/s0² ∇²s.
/// Only the first term is PSD; it couples every particle with every other one.
Eigen::MatrixXd hessian(const AreaPenalty& penalty, const Points& r);

} // namespace rbc::membrane
