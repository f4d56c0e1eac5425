#include "solver/mps/particles.hpp"

#include "solver/common/error.hpp"

namespace rbc::mps {

void Particles::resize(int n) {
  rbc::require(n >= 0, "Particles::resize: negative particle count ", n);
  const int old = size();
  auto grow_matrix = [&](Eigen::Matrix2Xd& m) {
    m.conservativeResize(2, n);
    if (n > old) m.rightCols(n - old).setZero();
  };
  auto grow_vector = [&](Eigen::VectorXd& v) {
    v.conservativeResize(n);
    if (n > old) v.tail(n - old).setZero();
  };
  grow_matrix(position_m);
  grow_matrix(velocity_m_s);
  grow_vector(pressure_Pa);
  grow_vector(number_density);
  grow_vector(density_kg_m3);
  grow_vector(viscosity_Pa_s);
  type.resize(static_cast<std::size_t>(n), ParticleType::fluid);
  phase.resize(static_cast<std::size_t>(n), Phase::plasma);
}

} // namespace rbc::mps
