#include "solver/rbc/background_factorisation.hpp"

#include "solver/common/error.hpp"
#include "solver/rbc/block_preconditioner.hpp"
#include "solver/rbc/coupled_step.hpp"

#include <cmath>

namespace rbc::coupled {
namespace {
CaseParameters assembling_case(CaseParameters p) {
  p.background_refactor_every_steps = 0;
  return p;
}
} // namespace

BackgroundFactorisation::BackgroundFactorisation(const CaseParameters& p, const Channel& channel,
                                                 const MembraneModel& model)
    : channel_(channel), assembler_(std::make_unique<CoupledStep>(assembling_case(p), channel, model)) {}

BackgroundFactorisation::~BackgroundFactorisation() {
  if (result_.valid()) result_.wait();
}

FactorSource BackgroundFactorisation::predict(const CoupledState& s, double dt, long steps_ahead) const {
  FactorSource out{s, dt};
  auto& P = out.state.particles;
  const double ahead_s = static_cast<double>(steps_ahead) * dt;
  for (int i = 0; i < P.size(); ++i) {
    const auto t = P.type[static_cast<std::size_t>(i)];
    if (t != mps::ParticleType::fluid && t != mps::ParticleType::membrane) continue;
    P.position_m.col(i) += ahead_s * P.velocity_m_s.col(i);
    double& x = P.position_m(0, i);
    x = std::fmod(x, channel_.length_m);
    if (x < 0) x += channel_.length_m;
  }
  return out;
}

void BackgroundFactorisation::launch(FactorSource predicted) {
  ensure_numerics(!pending(), "background factorisation: launched while one is pending");
  predicted_ = std::move(predicted);
  // The thread works on its own copy (assembly updates the number density), so the stored state
  // stays what a checkpoint must write.
  result_ = std::async(std::launch::async, [this, work = *predicted_]() mutable {
    const Eigen::SparseMatrix<double> m = assembler_->flipped_system(work.state, work.dt_s);
    return assembler_->factorise_block(m);
  });
}

std::pair<std::unique_ptr<BlockTriangularPreconditioner>, FactorSource> BackgroundFactorisation::take() {
  ensure_numerics(pending(), "background factorisation: nothing pending");
  auto f = result_.get(); // leaves result_ invalid, also when it rethrows
  FactorSource source = std::move(*predicted_);
  predicted_.reset();
  return {std::move(f), std::move(source)};
}

} // namespace rbc::coupled
