#pragma once
// Geometry of the closed membrane polyline. Particle i sits at column i of a 2xN matrix;
// spring element I joins particles I and I+1 (mod N); the bending spring of particle i is the
// turning angle between elements i-1 and i (positive where convex, so a simple
// counter-clockwise polygon's angles sum to 2π).
#include <Eigen/Core>

namespace rbc::membrane {

using Points = Eigen::Matrix2Xd; ///< membrane particle positions [m], one column per particle

/// Signed enclosed area [m²] (shoelace; positive for counter-clockwise order).
double signed_area(const Points& r);
/// Gradient ∂s/∂r_i [m] of the signed area s, one column per particle:
/// (∂s/∂x_i, ∂s/∂y_i) = ((y_{i+1} − y_{i−1})/2, (x_{i−1} − x_{i+1})/2).
Points signed_area_gradient(const Points& r);
/// Total length [m] of the closed polyline.
double perimeter(const Points& r);
/// Length [m] of each spring element I (particles I, I+1).
Eigen::VectorXd element_lengths(const Points& r);
/// Turning angle θ_i [rad] at each particle i, in (−π, π).
Eigen::VectorXd turning_angles(const Points& r);
/// Area centroid [m] of the enclosed region.
Eigen::Vector2d centroid(const Points& r);
/// True if no two non-adjacent elements intersect.
bool is_simple(const Points& r);

} // namespace rbc::membrane
