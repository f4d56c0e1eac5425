#pragma once
// The stretch-spring stiffness used in the implicit velocity solve (coupled_step.hpp).
//
// The full Hessian of Eq. (1) per element is k_L/l0^2 u u^T + k_L (l - l0)/(l0^2 l) (I - u u^T).
// Its transverse ("geometric") part penalises a *straight-line* displacement perpendicular to a
// stretched element, which is what a linearised step makes of a rotation: with the stiff
// springs of small Ca_B (k_L = 2e-8 N, (dt/d0^2) k_L/l0^2 ~ 1e4 times the viscous term) it
// locks rigid rotation and tank-treading of the whole cell, although a finite rotation costs
// no energy at all. The Gauss-Newton part k_L/l0^2 u u^T alone is positive semi-definite and
// exactly annihilates every motion that keeps the element lengths to first order (rigid
// rotation, tangential sliding); the transverse part stays in the explicit force.
#include "solver/membrane/spring_energy.hpp"

#include <vector>

namespace rbc::coupled {

/// Adds scale * (k_B/2) f''(theta_i - theta_ref_i) grad(theta_i) grad(theta_i)^T of every bending
/// spring, f(x) = tan^2(x/2) (Eqs. 2, 5): the Gauss-Newton part of the bending Hessian. It is
/// positive semi-definite for |x| < pi and annihilates rigid rotation exactly (theta is
/// invariant under rotation, so grad(theta) . (omega x r) = 0), whereas the PSD-projected
/// full Hessian (with the f'(x) grad^2(theta) part) picks up a stiffness against rotation as
/// soon as the membrane carries bending stress. The f' grad^2(theta) part stays explicit.
void add_bending_gauss_newton_hessian(const membrane::BendingSprings& springs, const membrane::Points& r,
                                      std::vector<Eigen::Triplet<double>>& triplets, int offset, double scale);

/// Adds scale * (k_L/l0_I^2) u_I u_I^T blocks of every element I (particles I, I+1) as
/// triplets at rows/columns offset + 2*particle + axis.
void add_stretch_gauss_newton_hessian(const membrane::StretchSprings& springs, const membrane::Points& r,
                                      std::vector<Eigen::Triplet<double>>& triplets, int offset, double scale);

} // namespace rbc::coupled
