#include "solver/rbc/velocity_block_factor.hpp"

#include "solver/common/error.hpp"
#include "solver/rbc/cholmod_llt.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <vector>

namespace rbc::coupled {

using Sparse = Eigen::SparseMatrix<double>;

struct VelocityBlockFactor::Impl {
  bool scalar = false;
  CholmodLlt factor;           ///< A (vector), or A_ff (scalar)
  std::vector<int> uncoupled;  ///< scalar: the particle of each row of A_ff
  std::vector<int> coupled;    ///< scalar: the coupled set's particles
  Sparse coupling;             ///< scalar: A_mf, coupled set x free particles
  Eigen::MatrixXd w;           ///< scalar: A_ff^-1 A_fm
  Eigen::LLT<Eigen::MatrixXd> schur; ///< scalar: S, 2 unknowns per coupled particle
};

namespace {

/// Marks every particle k (and its partner l) where an entry of `a` breaks A = A_s (x) I_2: an x-y
/// entry, or an x-x entry that the y-y one does not repeat exactly. The inertia and viscous entries
/// are computed alike for both components (coupled_step.cpp), so they match bit for bit.
std::vector<char> coupled_set(const Sparse& a) {
  const Eigen::Index particles = a.cols() / 2;
  std::vector<char> mark(static_cast<std::size_t>(particles), 0);
  auto set = [&](Eigen::Index k) { mark[static_cast<std::size_t>(k)] = 1; };
  for (Eigen::Index k = 0; k < particles; ++k) {
    Sparse::InnerIterator x(a, 2 * k), y(a, 2 * k + 1);
    // Walk both columns by partner particle; rows are sorted.
    while (x || y) {
      if (x && x.row() % 2 == 1) { set(k), set(x.row() / 2), ++x; continue; }
      if (y && y.row() % 2 == 0) { set(k), set(y.row() / 2), ++y; continue; }
      const Eigen::Index lx = x ? x.row() / 2 : particles, ly = y ? y.row() / 2 : particles;
      if (lx == ly) {
        if (x.value() != y.value()) set(k), set(lx);
        ++x, ++y;
      } else if (lx < ly) {
        set(k), set(lx), ++x;
      } else {
        set(k), set(ly), ++y;
      }
    }
  }
  return mark;
}

} // namespace

VelocityBlockFactor::VelocityBlockFactor() = default;
VelocityBlockFactor::~VelocityBlockFactor() = default;
VelocityBlockFactor::VelocityBlockFactor(VelocityBlockFactor&&) noexcept = default;
VelocityBlockFactor& VelocityBlockFactor::operator=(VelocityBlockFactor&&) noexcept = default;

void VelocityBlockFactor::compute(const Sparse& a, VelocityFactorKind kind, FactorOrdering ordering) {
  ensure_numerics(a.rows() > 0 && a.rows() == a.cols() && a.rows() % 2 == 0, "velocity block: a ", a.rows(), " x ",
                  a.cols(), " matrix is not square with two unknowns per particle");
  auto f = std::make_unique<Impl>();
  std::vector<char> mark;
  if (kind == VelocityFactorKind::scalar) mark = coupled_set(a);
  const auto coupled_count = static_cast<long>(std::count(mark.begin(), mark.end(), 1));
  const Eigen::Index particles = a.cols() / 2;
  if (kind == VelocityFactorKind::vector || coupled_count > max_coupled_particles || coupled_count == particles) {
    factorise_llt(f->factor, a, ordering, "the velocity block");
    impl_ = std::move(f);
    return;
  }
  f->scalar = true;
  std::vector<int> position(static_cast<std::size_t>(particles)); // row in A_ff, or in the coupled set
  for (Eigen::Index k = 0; k < particles; ++k) {
    auto& list = mark[static_cast<std::size_t>(k)] ? f->coupled : f->uncoupled;
    position[static_cast<std::size_t>(k)] = static_cast<int>(list.size());
    list.push_back(static_cast<int>(k));
  }
  const auto nf = static_cast<Eigen::Index>(f->uncoupled.size()), nm = static_cast<Eigen::Index>(f->coupled.size());
  // A_ff and A_fm from the x-x entries (column-major, rows in order: insertBack), A_mf from the
  // free columns' coupled rows, A_MM whole.
  Sparse a_ff(nf, nf), a_fm(nf, nm);
  std::vector<Eigen::Triplet<double>> a_mf;
  a_ff.reserve(a.nonZeros() / 4 + nf);
  a_fm.reserve(nm * 64);
  Eigen::MatrixXd a_mm = Eigen::MatrixXd::Zero(2 * nm, 2 * nm);
  for (Eigen::Index k = 0; k < particles; ++k) {
    const bool k_coupled = mark[static_cast<std::size_t>(k)] != 0;
    const Eigen::Index col = position[static_cast<std::size_t>(k)];
    (k_coupled ? a_fm : a_ff).startVec(col);
    for (int c = 0; c < 2; ++c)
      for (Sparse::InnerIterator it(a, 2 * k + c); it; ++it) {
        const Eigen::Index l = it.row() / 2, row = position[static_cast<std::size_t>(l)];
        const bool l_coupled = mark[static_cast<std::size_t>(l)] != 0;
        if (k_coupled && l_coupled) a_mm(2 * row + it.row() % 2, 2 * col + c) = it.value();
        else if (c == 0 && !l_coupled) (k_coupled ? a_fm : a_ff).insertBack(row, col) = it.value();
        else if (c == 0) a_mf.emplace_back(row, col, it.value());
      }
  }
  a_ff.finalize();
  a_fm.finalize();
  factorise_llt(f->factor, a_ff, ordering, "the velocity block's scalar part");
  if (nm > 0) {
    f->coupling.resize(nm, nf);
    f->coupling.setFromTriplets(a_mf.begin(), a_mf.end());
    f->w = f->factor.solve(Eigen::MatrixXd(a_fm));
    const Eigen::MatrixXd g = f->coupling * f->w; // A_mf A_ff^-1 A_fm
    for (Eigen::Index j = 0; j < nm; ++j)
      for (Eigen::Index i = 0; i < nm; ++i)
        for (int c = 0; c < 2; ++c) a_mm(2 * i + c, 2 * j + c) -= g(i, j);
    f->schur.compute(a_mm);
    ensure_numerics(f->schur.info() == Eigen::Success, "block preconditioner: the velocity block's Schur complement on ",
                    nm, " coupled particles is not positive definite");
  }
  impl_ = std::move(f);
}

Eigen::VectorXd VelocityBlockFactor::solve(const Eigen::VectorXd& r) const {
  const Impl& f = *impl_;
  if (!f.scalar) return f.factor.solve(r);
  const auto nf = static_cast<Eigen::Index>(f.uncoupled.size()), nm = static_cast<Eigen::Index>(f.coupled.size());
  Eigen::MatrixXd rf(nf, 2);
  for (Eigen::Index i = 0; i < nf; ++i) rf.row(i) = r.segment<2>(2 * f.uncoupled[static_cast<std::size_t>(i)]).transpose();
  Eigen::MatrixXd y = f.factor.solve(rf); // A_ff^-1 r_f for both components
  Eigen::VectorXd out(r.size());
  if (nm > 0) {
    // x_M = S^-1 (r_M - A_MF y), then x_F = y - W x_M.
    const Eigen::MatrixXd ay = f.coupling * y;
    Eigen::VectorXd z(2 * nm);
    for (Eigen::Index j = 0; j < nm; ++j)
      z.segment<2>(2 * j) = r.segment<2>(2 * f.coupled[static_cast<std::size_t>(j)]) - ay.row(j).transpose();
    const Eigen::VectorXd xm = f.schur.solve(z);
    const Eigen::Map<const Eigen::Matrix<double, 2, Eigen::Dynamic>> xm_by_particle(xm.data(), 2, nm);
    y.noalias() -= f.w * xm_by_particle.transpose();
    for (Eigen::Index j = 0; j < nm; ++j) out.segment<2>(2 * f.coupled[static_cast<std::size_t>(j)]) = xm.segment<2>(2 * j);
  }
  for (Eigen::Index i = 0; i < nf; ++i) out.segment<2>(2 * f.uncoupled[static_cast<std::size_t>(i)]) = y.row(i).transpose();
  return out;
}

int VelocityBlockFactor::coupled_particles() const {
  return impl_ && impl_->scalar ? static_cast<int>(impl_->coupled.size()) : -1;
}

} // namespace rbc::coupled
