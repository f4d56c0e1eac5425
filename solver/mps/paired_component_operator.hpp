#pragma once
// The two velocity components of the implicit viscous step share one matrix A (m x m): the
// system is blockdiag(A, A) on 2m unknowns. PairedComponentOperator applies it to a vector of
// interleaved components (x of unknown u at 2u, y at 2u+1, the storage of an Eigen::Matrix2Xd),
// reading each entry of A once for both components. Given to Eigen's ConjugateGradient as a
// matrix-free operator (Eigen's "Matrix-free solvers" pattern), one CG solves both components:
// the matrix traffic, which bounds the sparse product, is shared, and the Krylov space is the
// union of both (measured: BENCHMARKS.md, "x and y in one CG").
//
// PairedComponentPreconditioner applies a scalar preconditioner of A, set up elsewhere on A
// itself (so a factorisation is not made twice), to each component; the two-level one makes
// a single coarse solve for both.
#include "solver/mps/sparse_spd_solver.hpp"
#include "solver/mps/two_level_preconditioner.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <type_traits>

namespace rbc::mps {
class PairedComponentOperator;
}

namespace Eigen::internal {
template <> struct traits<rbc::mps::PairedComponentOperator> : public traits<Eigen::SparseMatrix<double>> {};
} // namespace Eigen::internal

namespace rbc::mps {

class PairedComponentOperator : public Eigen::EigenBase<PairedComponentOperator> {
public:
  using Scalar = double;
  using RealScalar = double;
  using StorageIndex = int;
  enum { ColsAtCompileTime = Eigen::Dynamic, MaxColsAtCompileTime = Eigen::Dynamic, IsRowMajor = false };

  PairedComponentOperator() = default;
  explicit PairedComponentOperator(const SymmetricCsrMatrix& a) : a_(&a) {}

  [[nodiscard]] Eigen::Index rows() const { return 2 * a_->rows(); }
  [[nodiscard]] Eigen::Index cols() const { return 2 * a_->cols(); }
  [[nodiscard]] const SymmetricCsrMatrix& matrix() const { return *a_; }

  template <typename Rhs>
  Eigen::Product<PairedComponentOperator, Rhs, Eigen::AliasFreeProduct> operator*(const Eigen::MatrixBase<Rhs>& x) const {
    return Eigen::Product<PairedComponentOperator, Rhs, Eigen::AliasFreeProduct>(*this, x.derived());
  }

  /// dst += alpha * blockdiag(A, A) * src on interleaved vectors. Per row and component the sum
  /// runs over the row's entries in storage order, as SymmetricCsrMatrix's own product does.
  template <typename Dest> void add_product(Dest& dst, const Eigen::Ref<const Eigen::VectorXd>& src, double alpha) const {
    const int m = static_cast<int>(a_->rows());
    const int* outer = a_->outer();
    const int* inner = a_->inner();
    const double* value = a_->value();
    const double* x = src.data();
    // The two components as one two-lane packet (SSE2 / NEON through Eigen): each lane does the
    // scalar multiply-add in the scalar order, so the sums are bit for bit those of a scalar loop,
    // with half the instructions.
    using Pair = Eigen::Array2d;
    for (int r = 0; r < m; ++r) {
      Pair s = Pair::Zero();
      for (int k = outer[r]; k < outer[r + 1]; ++k) s += value[k] * Eigen::Map<const Pair>(x + 2 * inner[k]);
      dst.coeffRef(2 * r) += alpha * s[0];
      dst.coeffRef(2 * r + 1) += alpha * s[1];
    }
  }

private:
  const SymmetricCsrMatrix* a_ = nullptr;
};

/// Applies a scalar preconditioner of A (already computed on A) to each component.
template <typename ScalarPreconditioner> class PairedComponentPreconditioner {
public:
  void set_scalar(const ScalarPreconditioner* p) { scalar_ = p; }
  PairedComponentPreconditioner& analyzePattern(const PairedComponentOperator&) { return *this; }
  PairedComponentPreconditioner& factorize(const PairedComponentOperator&) { return *this; }
  PairedComponentPreconditioner& compute(const PairedComponentOperator&) { return *this; }
  [[nodiscard]] Eigen::ComputationInfo info() const { return scalar_ ? Eigen::Success : Eigen::InvalidInput; }

  template <typename Rhs> Eigen::VectorXd solve(const Rhs& r) const {
    const Eigen::Ref<const Eigen::VectorXd> in(r);
    if constexpr (std::is_same_v<ScalarPreconditioner, TwoLevelPreconditioner>) {
      return scalar_->solve_interleaved(in);  // one coarse solve for both components
    } else {
      using Strided = Eigen::Map<const Eigen::VectorXd, 0, Eigen::InnerStride<2>>;
      using StridedOut = Eigen::Map<Eigen::VectorXd, 0, Eigen::InnerStride<2>>;
      const Eigen::Index m = in.size() / 2;
      Eigen::VectorXd z(in.size());
      for (int c = 0; c < 2; ++c) StridedOut(z.data() + c, m) = scalar_->solve(Strided(in.data() + c, m));
      return z;
    }
  }

private:
  const ScalarPreconditioner* scalar_ = nullptr;
};

} // namespace rbc::mps

namespace Eigen::internal {
template <typename Rhs>
struct generic_product_impl<rbc::mps::PairedComponentOperator, Rhs, SparseShape, DenseShape, GemvProduct>
    : generic_product_impl_base<rbc::mps::PairedComponentOperator, Rhs,
                                generic_product_impl<rbc::mps::PairedComponentOperator, Rhs>> {
  using Scalar = typename Product<rbc::mps::PairedComponentOperator, Rhs>::Scalar;
  template <typename Dest>
  static void scaleAndAddTo(Dest& dst, const rbc::mps::PairedComponentOperator& lhs, const Rhs& rhs, const Scalar& alpha) {
    lhs.add_product(dst, rhs, alpha);
  }
};
} // namespace Eigen::internal
