#pragma once
// The block preconditioner's sparse factors (block_preconditioner.hpp, velocity_block_factor.hpp):
// CHOLMOD simplicial LL^T in the ordering asked for, analysed under the process-wide lock of
// cholmod_analysis_lock.hpp.
#include "solver/common/error.hpp"
#include "solver/rbc/cholmod_analysis_lock.hpp"
#include "solver/rbc/velocity_block_factor.hpp"

#include <Eigen/CholmodSupport>

#include <mutex>

namespace rbc::coupled {

using CholmodLlt = Eigen::CholmodSimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower>;

/// Analyses and factorises `a` into `f`; throws NumericalError naming `what` if `a` is not positive
/// definite.
inline void factorise_llt(CholmodLlt& f, const Eigen::SparseMatrix<double>& a, FactorOrdering ordering,
                          const char* what) {
  f.cholmod().nmethods = 1;
  f.cholmod().method[0].ordering = ordering == FactorOrdering::amd ? CHOLMOD_AMD : CHOLMOD_METIS;
  {
    const std::lock_guard<std::mutex> lock(cholmod_analysis_mutex());
    f.analyzePattern(a);
  }
  f.factorize(a);
  ensure_numerics(f.info() == Eigen::Success, "block preconditioner: ", what, " is not positive definite (CHOLMOD status ",
                  f.cholmod().status, ", ", a.rows(), " unknowns)");
}

} // namespace rbc::coupled
