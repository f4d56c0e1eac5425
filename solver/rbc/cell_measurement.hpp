#pragma once
// What is measured on the cell every step (Tsubota & Wada 2010, Sec. II C, Fig. 1(d)):
// the inclination phi_LA of its longitudinal axis, the angle phi_Mem of a marker particle
// about the centre of gravity, the elongation D, and the health checks (area, inner fluid on its side).
#include <Eigen/Core>

#include <vector>

namespace rbc::coupled {

/// Maps an angle of a line (defined modulo pi) into (-pi/2, pi/2], as in Fig. 1(d).
double line_angle(double angle_rad);

/// Second moment of area of a closed polygon about its centroid [m^4]: [[Ixx, Ixy], [Ixy, Iyy]]
/// with Ixx = ∫(x - xc)^2 dA (spread along x), from Green's theorem over the edges.
Eigen::Matrix2d central_second_moment(const Eigen::Matrix2Xd& r);

/// phi_LA: direction of the largest spread of the area (eigenvector of the central second
/// moment with the larger eigenvalue), in (-pi/2, pi/2].
double longitudinal_axis_angle(const Eigen::Matrix2Xd& r);

/// Taylor deformation parameter D = (a - b)/(a + b) of the ellipse with the polygon's central
/// second moment (a, b its semi-axes, a/b = sqrt(lambda_max/lambda_min)): 0 for a circle, exact
/// for an ellipse. The paper judges deformation by eye ("a more elongated RBC shape", Sec. III A;
/// "compressed ... in the longitudinal direction", Sec. III B); D is the usual number for both
/// (Taylor 1934; Keller & Skalak 1982), so the suite can check those statements.
double taylor_deformation(const Eigen::Matrix2Xd& r);

/// phi_Mem: angle between the x axis and the line from the area centroid to particle `marker`,
/// in (-pi/2, pi/2].
double marker_angle(const Eigen::Matrix2Xd& r, int marker);

/// True if p lies inside the closed polygon r (crossing-number test; points on the boundary
/// may go either way).
bool inside_polygon(const Eigen::Matrix2Xd& r, const Eigen::Vector2d& p);

/// inside_polygon for a point of the periodic channel: tested at its x-image nearest the
/// cell's centroid `centre` (the cell polygon `r` unwrapped, period `period_m`).
bool inside_periodic_cell(const Eigen::Matrix2Xd& r, const Eigen::Vector2d& centre, double period_m,
                          Eigen::Vector2d p);

/// Returns the polygon with every vertex moved by a multiple of `period_m` in x so that the
/// chain is continuous (the membrane as one piece even when it straddles the periodic seam).
Eigen::Matrix2Xd unwrap_periodic(const Eigen::Matrix2Xd& r, double period_m);

} // namespace rbc::coupled
