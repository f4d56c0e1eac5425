#pragma once
// The symmetric matrices of the MPS step (implicit viscosity, pressure Poisson equation) as plain
// CSR arrays whose rows need not be sorted: SymmetricPairAssembler writes each row's diagonal
// first and then its off-diagonal entries in the order the pairs came, in one pass over the pair
// list. An Eigen::SparseMatrix must keep every row sorted (Eigen states it in its storage
// documentation, merge request 1099), and sorting cost a second pass that scattered every entry
// once more: at 102k particles 18.3 ms against 6.4 ms for the viscous matrix (BENCHMARKS.md,
// "One pass into unsorted rows").
//
// So this is a type of its own, given to Eigen's ConjugateGradient as a matrix-free operator
// (Eigen's "Matrix-free solvers" pattern), with the InnerIterator that Eigen's
// DiagonalPreconditioner and TwoLevelPreconditioner read it through. sorted() gives the
// Eigen::SparseMatrix the direct methods (CHOLMOD, incomplete Cholesky) need.
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <vector>

namespace rbc::mps {
class SymmetricCsrMatrix;
/// Row-major CSR storage; the systems are symmetric, so it is also their CSC form.
using SparseMatrixRM = Eigen::SparseMatrix<double, Eigen::RowMajor>;
} // namespace rbc::mps

namespace Eigen::internal {
template <> struct traits<rbc::mps::SymmetricCsrMatrix> : public traits<Eigen::SparseMatrix<double>> {};
} // namespace Eigen::internal

namespace rbc::mps {

class SymmetricCsrMatrix : public Eigen::EigenBase<SymmetricCsrMatrix> {
public:
  using Scalar = double;
  using RealScalar = double;
  using StorageIndex = int;
  enum { ColsAtCompileTime = Eigen::Dynamic, MaxColsAtCompileTime = Eigen::Dynamic, IsRowMajor = false };

  SymmetricCsrMatrix() = default;
  /// A copy of an Eigen matrix (which must be symmetric; not checked).
  explicit SymmetricCsrMatrix(const SparseMatrixRM& a);

  [[nodiscard]] Eigen::Index rows() const { return static_cast<Eigen::Index>(outer_.empty() ? 0 : outer_.size() - 1); }
  [[nodiscard]] Eigen::Index cols() const { return rows(); }
  [[nodiscard]] Eigen::Index outerSize() const { return rows(); }
  [[nodiscard]] Eigen::Index nonZeros() const { return static_cast<Eigen::Index>(value_.size()); }
  [[nodiscard]] const int* outer() const { return outer_.data(); }
  [[nodiscard]] const int* inner() const { return inner_.data(); }
  [[nodiscard]] const double* value() const { return value_.data(); }

  /// The same matrix as an Eigen::SparseMatrix, rows sorted (for the direct methods and tests).
  [[nodiscard]] SparseMatrixRM sorted() const;

  /// Reads one row in storage order; the interface Eigen's preconditioners use on a sparse matrix.
  class InnerIterator {
  public:
    InnerIterator(const SymmetricCsrMatrix& a, Eigen::Index row)
        : a_(a), row_(row), k_(a.outer_[static_cast<std::size_t>(row)]), end_(a.outer_[static_cast<std::size_t>(row) + 1]) {}
    InnerIterator& operator++() {
      ++k_;
      return *this;
    }
    explicit operator bool() const { return k_ < end_; }
    [[nodiscard]] Eigen::Index row() const { return row_; }
    [[nodiscard]] Eigen::Index col() const { return a_.inner_[static_cast<std::size_t>(k_)]; }
    [[nodiscard]] Eigen::Index index() const { return col(); }
    [[nodiscard]] double value() const { return a_.value_[static_cast<std::size_t>(k_)]; }

  private:
    const SymmetricCsrMatrix& a_;
    Eigen::Index row_;
    int k_;
    int end_;
  };

  template <typename Rhs>
  Eigen::Product<SymmetricCsrMatrix, Rhs, Eigen::AliasFreeProduct> operator*(const Eigen::MatrixBase<Rhs>& x) const {
    return Eigen::Product<SymmetricCsrMatrix, Rhs, Eigen::AliasFreeProduct>(*this, x.derived());
  }

  /// dst += alpha * A * src, each row summed in storage order. The product is alias-free, as with
  /// any Eigen matrix-free operator: `x = A * x` or `x -= A * x` would read x while writing it, so
  /// the destination must be another vector.
  template <typename Dest> void add_product(Dest& dst, const Eigen::Ref<const Eigen::VectorXd>& src, double alpha) const {
    const int m = static_cast<int>(rows());
    const double* x = src.data();
    for (int r = 0; r < m; ++r) {
      double s = 0.0;
      for (int k = outer_[static_cast<std::size_t>(r)]; k < outer_[static_cast<std::size_t>(r) + 1]; ++k)
        s += value_[static_cast<std::size_t>(k)] * x[inner_[static_cast<std::size_t>(k)]];
      dst.coeffRef(r) += alpha * s;
    }
  }

private:
  friend class SymmetricPairAssembler;
  std::vector<int> outer_;
  std::vector<int> inner_;
  std::vector<double> value_;
};

} // namespace rbc::mps

namespace Eigen::internal {
template <typename Rhs>
struct generic_product_impl<rbc::mps::SymmetricCsrMatrix, Rhs, SparseShape, DenseShape, GemvProduct>
    : generic_product_impl_base<rbc::mps::SymmetricCsrMatrix, Rhs, generic_product_impl<rbc::mps::SymmetricCsrMatrix, Rhs>> {
  using Scalar = typename Product<rbc::mps::SymmetricCsrMatrix, Rhs>::Scalar;
  template <typename Dest>
  static void scaleAndAddTo(Dest& dst, const rbc::mps::SymmetricCsrMatrix& lhs, const Rhs& rhs, const Scalar& alpha) {
    lhs.add_product(dst, rhs, alpha);
  }
};
} // namespace Eigen::internal
