#pragma once
// CHOLMOD's METIS ordering draws its random numbers from the C library's rand(), whose state is one
// per process (Debian's libmetis5 is built without GKlib's own generator), and reseeds it with
// srand() on every call. Two analyses at once on two threads (the solver's and the background
// factorisation's) would interleave those draws, and the orderings, hence the factors' roundoff,
// would depend on thread timing. Every CHOLMOD analysis of the coupled solve therefore runs under this
// one lock; the numerical factorisations, which draw nothing, run outside it. (The MPS core's
// reference CHOLMOD solver, solver/mps/sparse_spd_solver.cpp, runs on one thread and does not take it.)
#include <mutex>

namespace rbc::coupled {

/// Process-wide, like the rand() state it guards.
inline std::mutex& cholmod_analysis_mutex() {
  static std::mutex m;
  return m;
}

} // namespace rbc::coupled
