#pragma once
// Placing the relaxed cell in the solver's frame and the numbers the paper quotes for it
// (Sec. II C: 8 µm long, 2.6 µm thick at the concave part; Sec. III B: −0.01π < θ0 ≤ 0.11π;
// area 70 % of the swollen circle, perimeter equal to the circle's).
#include "solver/membrane/polygon.hpp"

namespace rbc::shape_prep {

/// Translates the area centroid to the origin and rotates the principal axis of the largest
/// second moment of area onto x, so that the long axis lies along x. Of the two rotations that
/// do this, the one that puts particle 0 at x ≥ 0 is taken. Rotation keeps the order
/// counter-clockwise.
membrane::Points align_to_principal_axes(const membrane::Points& r);

/// Largest particle distance between two shapes with the same particle order after the rigid
/// motion (translation + rotation, Kabsch) that best overlays `b` onto `a`.
double max_vertex_difference_after_alignment(const membrane::Points& a, const membrane::Points& b);

struct ShapeMetrics {
  double length_m = 0.0;            ///< extent along x (long axis) after alignment
  double concave_thickness_m = 0.0; ///< width of the waist: chord along y through the centroid
  double max_thickness_m = 0.0;     ///< extent along y (rim thickness)
  double theta0_min_rad = 0.0;
  double theta0_max_rad = 0.0;
  double area_m2 = 0.0;
  double perimeter_m = 0.0;
  double area_ratio = 0.0;               ///< vs the swollen polygon
  double perimeter_ratio = 0.0;          ///< vs the swollen polygon
  double area_ratio_to_circle = 0.0;     ///< vs π φ²/4
  double perimeter_ratio_to_circle = 0.0; ///< vs π φ
  int waist_crossings = 0;               ///< intersections of the y axis with the membrane
  bool biconcave = false;                ///< concave (θ < 0) particles exist on both sides of the x axis
};

/// Metrics of an aligned shape (`align_to_principal_axes`) relative to the swollen polygon
/// `swollen` and the circle of diameter `diameter_m`.
ShapeMetrics measure_shape(const membrane::Points& aligned, const membrane::Points& swollen, double diameter_m);

} // namespace rbc::shape_prep
