#include "solver/membrane/polygon.hpp"

#include <cmath>

namespace rbc::membrane {

namespace {
double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Orientation-based segment test (closed segments, collinear overlaps count as intersecting).
bool on_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& x) {
  return std::min(p.x(), q.x()) <= x.x() && x.x() <= std::max(p.x(), q.x()) &&
         std::min(p.y(), q.y()) <= x.y() && x.y() <= std::max(p.y(), q.y());
}
int sign(double v) { return (v > 0.0) - (v < 0.0); }
bool segments_intersect(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2, const Eigen::Vector2d& q1,
                        const Eigen::Vector2d& q2) {
  const int d1 = sign(cross(q2 - q1, p1 - q1));
  const int d2 = sign(cross(q2 - q1, p2 - q1));
  const int d3 = sign(cross(p2 - p1, q1 - p1));
  const int d4 = sign(cross(p2 - p1, q2 - p1));
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  if (d1 == 0 && on_segment(q1, q2, p1)) return true;
  if (d2 == 0 && on_segment(q1, q2, p2)) return true;
  if (d3 == 0 && on_segment(p1, p2, q1)) return true;
  if (d4 == 0 && on_segment(p1, p2, q2)) return true;
  return false;
}
} // namespace

double signed_area(const Points& r) {
  const Eigen::Index n = r.cols();
  double twice = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index j = (i + 1) % n;
    twice += r(0, i) * r(1, j) - r(0, j) * r(1, i);
  }
  return 0.5 * twice;
}

Points signed_area_gradient(const Points& r) {
  const Eigen::Index n = r.cols();
  Points g(2, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index prev = (i + n - 1) % n;
    const Eigen::Index next = (i + 1) % n;
    g(0, i) = 0.5 * (r(1, next) - r(1, prev));
    g(1, i) = 0.5 * (r(0, prev) - r(0, next));
  }
  return g;
}

Eigen::VectorXd element_lengths(const Points& r) {
  const Eigen::Index n = r.cols();
  Eigen::VectorXd l(n);
  for (Eigen::Index i = 0; i < n; ++i) l(i) = (r.col((i + 1) % n) - r.col(i)).norm();
  return l;
}

double perimeter(const Points& r) { return element_lengths(r).sum(); }

Eigen::VectorXd turning_angles(const Points& r) {
  const Eigen::Index n = r.cols();
  Eigen::VectorXd theta(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d a = r.col(i) - r.col((i + n - 1) % n); // element i-1
    const Eigen::Vector2d b = r.col((i + 1) % n) - r.col(i);     // element i
    theta(i) = std::atan2(cross(a, b), a.dot(b));
  }
  return theta;
}

Eigen::Vector2d centroid(const Points& r) {
  const Eigen::Index n = r.cols();
  // Shifting to the first vertex first keeps the formula accurate far from the origin.
  const Eigen::Vector2d o = r.col(0);
  double twice_area = 0.0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d p = r.col(i) - o;
    const Eigen::Vector2d q = r.col((i + 1) % n) - o;
    const double c = cross(p, q);
    twice_area += c;
    sum += c * (p + q);
  }
  return o + sum / (3.0 * twice_area);
}

bool is_simple(const Points& r) {
  const Eigen::Index n = r.cols();
  if (n < 3) return false;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d p1 = r.col(i);
    const Eigen::Vector2d p2 = r.col((i + 1) % n);
    // Adjacent elements share a vertex; they only overlap if the polyline folds straight back.
    const Eigen::Vector2d p3 = r.col((i + 2) % n);
    if (cross(p2 - p1, p3 - p2) == 0.0 && (p2 - p1).dot(p3 - p2) < 0.0) return false;
    for (Eigen::Index j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue; // elements n-1 and 0 are adjacent
      if (segments_intersect(p1, p2, r.col(j), r.col((j + 1) % n))) return false;
    }
  }
  return true;
}

} // namespace rbc::membrane
