#include "solver/rbc/block_preconditioner.hpp"

#include "solver/common/error.hpp"
#include "solver/rbc/cholmod_llt.hpp"

#include <cmath>

namespace rbc::coupled {

using Sparse = Eigen::SparseMatrix<double>;

struct BlockTriangularPreconditioner::Factors {
  VelocityBlockFactor velocity; ///< A
  CholmodLlt schur;             ///< S^
  Sparse gradient;              ///< B^T (velocity rows, pressure columns)
};

BlockTriangularPreconditioner::BlockTriangularPreconditioner() = default;
BlockTriangularPreconditioner::~BlockTriangularPreconditioner() = default;
BlockTriangularPreconditioner::BlockTriangularPreconditioner(BlockTriangularPreconditioner&&) noexcept = default;
BlockTriangularPreconditioner&
BlockTriangularPreconditioner::operator=(BlockTriangularPreconditioner&&) noexcept = default;

void BlockTriangularPreconditioner::compute(const Sparse& m, int velocity_rows, double schur_beta,
                                            int uniform_pressure_rows, FactorOrdering ordering,
                                            VelocityFactorKind velocity) {
  ensure_numerics(velocity_rows > 0 && velocity_rows < m.rows() && m.rows() == m.cols(),
                  "block preconditioner: ", velocity_rows, " velocity rows of a ", m.rows(), " x ", m.cols(),
                  " matrix");
  ensure_numerics(uniform_pressure_rows >= 0 && uniform_pressure_rows <= m.rows() - velocity_rows,
                  "block preconditioner: ", uniform_pressure_rows, " uniform-pressure rows of ",
                  m.rows() - velocity_rows, " pressure unknowns");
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

  f->velocity.compute(a, velocity, ordering);
  factorise_llt(f->schur, schur, ordering, "the Schur approximation");
  lambda_ = deflation_ = 0;
  uniform_rows_ = uniform_pressure_rows;
  if (uniform_rows_ > 0) {
    // S v = C v + B A^-1 B^T v with the factor just made; B is the flipped lower-left block.
    Eigen::VectorXd v = Eigen::VectorXd::Zero(np);
    v.head(uniform_rows_).setConstant(1.0 / std::sqrt(static_cast<double>(uniform_rows_)));
    const Eigen::VectorXd a_inv_gv = f->velocity.solve(Eigen::VectorXd(f->gradient * v));
    const Eigen::VectorXd sv = -Sparse(m.bottomRightCorner(np, np)) * v + m.bottomLeftCorner(np, nv) * a_inv_gv;
    const double vsv = v.dot(sv), vhv = v.dot(schur * v);
    // Positive whenever S is positive definite (the symmetric adjoint system). The non-symmetric
    // gradient variants need not give that, and with the difference gradient and no gauge
    // compressibility v is a null vector of S (v^T S v is roundoff): there S^ is left as it is.
    if (std::isfinite(vsv) && vhv > 0 && vsv > 1e-12 * vhv) {
      lambda_ = vsv / vhv;
      deflation_ = (1 - lambda_) / (lambda_ * vhv);
    } else {
      uniform_rows_ = 0;
    }
  }
  f_ = std::move(f);
  rows_ = m.rows();
  velocity_rows_ = velocity_rows;
}

int BlockTriangularPreconditioner::velocity_coupled_particles() const {
  return f_ ? f_->velocity.coupled_particles() : -1;
}

Eigen::VectorXd BlockTriangularPreconditioner::solve(const Eigen::VectorXd& r) const {
  // P [x; y] = [f; g]:  -S^ y = g,  A x = f - B^T y.
  const Eigen::Index nv = velocity_rows_, np = rows_ - velocity_rows_;
  Eigen::VectorXd out(rows_);
  const Eigen::VectorXd rp = r.tail(np);
  out.tail(np) = -f_->schur.solve(rp);
  if (uniform_rows_ > 0) // the deflated mode, S'^-1 = S^-1 + deflation v v^T with v = 1/sqrt(n) on those rows
    out.tail(np).head(uniform_rows_).array() -= deflation_ * rp.head(uniform_rows_).sum() / uniform_rows_;
  out.head(nv) = f_->velocity.solve(Eigen::VectorXd(r.head(nv) - f_->gradient * out.tail(np)));
  return out;
}

} // namespace rbc::coupled
