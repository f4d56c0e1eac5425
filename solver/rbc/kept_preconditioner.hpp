#pragma once
// Lets Eigen's GMRES use a factorisation made at an earlier step: compute() does nothing, and
// solve() applies the kept object. The coupled solve keeps its factors for several steps
// (refactor_every_steps) because factorising is the expensive part and the particles move little.
#include <Eigen/Core>

namespace rbc::coupled {

template <typename Kept> class KeptPreconditioner {
public:
  using StorageIndex = int;
  enum { ColsAtCompileTime = Eigen::Dynamic, MaxColsAtCompileTime = Eigen::Dynamic };
  template <typename M> KeptPreconditioner& analyzePattern(const M&) { return *this; }
  template <typename M> KeptPreconditioner& factorize(const M&) { return *this; }
  template <typename M> KeptPreconditioner& compute(const M&) { return *this; }
  template <typename Rhs> Eigen::VectorXd solve(const Rhs& b) const {
    ++applications;
    return kept->solve(Eigen::VectorXd(b));
  }
  [[nodiscard]] Eigen::ComputationInfo info() const { return Eigen::Success; }
  const Kept* kept = nullptr;
  mutable long applications = 0; ///< solve() calls (Eigen's DGMRES does not count its iterations)
};

} // namespace rbc::coupled
