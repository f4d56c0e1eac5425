#include "solver/rbc/block_preconditioner.hpp"

#include "solver/common/error.hpp"

#include <Eigen/CholmodSupport>

namespace rbc::coupled {

using Sparse = Eigen::SparseMatrix<double>;

struct BlockTriangularPreconditioner::Factors {
  Eigen::CholmodSimplicialLLT<Sparse, Eigen::Lower> velocity; ///< A
  Eigen::CholmodSimplicialLLT<Sparse, Eigen::Lower> schur;    ///< S^
  Sparse gradient;                                            ///< B^T (velocity rows, pressure columns)
  Factors() {
    for (auto* c : {&velocity.cholmod(), &schur.cholmod()}) {
      c->nmethods = 1;
      c->method[0].ordering = CHOLMOD_METIS;
    }
  }
};

BlockTriangularPreconditioner::BlockTriangularPreconditioner() = default;
BlockTriangularPreconditioner::~BlockTriangularPreconditioner() = default;
BlockTriangularPreconditioner::BlockTriangularPreconditioner(BlockTriangularPreconditioner&&) noexcept = default;
BlockTriangularPreconditioner&
BlockTriangularPreconditioner::operator=(BlockTriangularPreconditioner&&) noexcept = default;

void BlockTriangularPreconditioner::compute(const Sparse& m, int velocity_rows, double schur_beta) {
  ensure_numerics(velocity_rows > 0 && velocity_rows < m.rows() && m.rows() == m.cols(),
                  "block preconditioner: ", velocity_rows, " velocity rows of a ", m.rows(), " x ", m.cols(),
                  " matrix");
  const Eigen::Index nv = velocity_rows, np = m.rows() - velocity_rows;
  auto f = std::make_unique<Factors>();
  const Sparse a = m.topLeftCorner(nv, nv);
  f->gradient = m.topRightCorner(nv, np);
  // S^ = C + beta diag(B diag(A)^-1 B^T); C is the negated lower-right block.
  Sparse schur = -Sparse(m.bottomRightCorner(np, np));
  const Eigen::VectorXd inv_diag_a = a.diagonal().cwiseInverse();
  Eigen::VectorXd lumped = Eigen::VectorXd::Zero(np);
  for (Eigen::Index col = 0; col < np; ++col)
    for (Sparse::InnerIterator it(f->gradient, col); it; ++it) lumped(col) += it.value() * it.value() * inv_diag_a(it.row());
  for (Eigen::Index k = 0; k < np; ++k) schur.coeffRef(k, k) += schur_beta * lumped(k);

  f->velocity.compute(a);
  ensure_numerics(f->velocity.info() == Eigen::Success, "block preconditioner: the velocity block is not positive "
                  "definite (CHOLMOD status ", f->velocity.cholmod().status, ", ", nv, " unknowns)");
  f->schur.compute(schur);
  ensure_numerics(f->schur.info() == Eigen::Success, "block preconditioner: the Schur approximation is not positive "
                  "definite (CHOLMOD status ", f->schur.cholmod().status, ", ", np, " unknowns)");
  f_ = std::move(f);
  rows_ = m.rows();
  velocity_rows_ = velocity_rows;
}

Eigen::VectorXd BlockTriangularPreconditioner::solve(const Eigen::VectorXd& r) const {
  // P [x; y] = [f; g]:  -S^ y = g,  A x = f - B^T y.
  const Eigen::Index nv = velocity_rows_, np = rows_ - velocity_rows_;
  Eigen::VectorXd out(rows_);
  out.tail(np) = -f_->schur.solve(Eigen::VectorXd(r.tail(np)));
  out.head(nv) = f_->velocity.solve(Eigen::VectorXd(r.head(nv) - f_->gradient * out.tail(np)));
  return out;
}

} // namespace rbc::coupled
