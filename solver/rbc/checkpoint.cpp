#include "solver/rbc/checkpoint.hpp"

#include "solver/common/atomic_file.hpp"
#include "solver/common/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <vector>

namespace rbc::coupled {
namespace {

// Format 3 adds what the kept factors were made from (factor_sources.hpp). Still read: format 1
// (every archived run's, no sources) and format 2 (development builds of 2026-12-22, b30ee9f: the
// pending background factorisation only).
constexpr char magic[8] = {'R', 'B', 'C', 'C', 'K', 'P', 'T', '3'};
constexpr char magic_format1[8] = {'R', 'B', 'C', 'C', 'K', 'P', 'T', '1'};
constexpr char magic_format2[8] = {'R', 'B', 'C', 'C', 'K', 'P', 'T', '2'};

struct Writer {
  std::ofstream& os;
  template <typename T> void pod(const T& v) { os.write(reinterpret_cast<const char*>(&v), sizeof v); }
  template <typename T> void vec(const std::vector<T>& v) {
    pod(static_cast<std::uint64_t>(v.size()));
    os.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
  }
  template <typename M> void mat(const M& m) {
    pod(static_cast<std::uint64_t>(m.size()));
    os.write(reinterpret_cast<const char*>(m.data()), static_cast<std::streamsize>(m.size() * sizeof(double)));
  }
  void str(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    os.write(s.data(), static_cast<std::streamsize>(s.size()));
  }
  void state(const CoupledState& s) {
    const auto& P = s.particles;
    mat(P.position_m);
    mat(P.velocity_m_s);
    mat(P.pressure_Pa);
    mat(P.number_density);
    mat(P.density_kg_m3);
    mat(P.viscosity_Pa_s);
    vec(P.type);
    vec(P.phase);
    vec(s.membrane);
    pod(s.marker);
    pod(s.step);
    pod(s.time_s);
    pod(s.area0_m2);
    pod(s.inner_count);
    pod(s.transmural_pressure_Pa);
  }
};

struct Reader {
  std::ifstream& is;
  std::string name;
  void check() const { require(is.good(), "checkpoint '", name, "' is truncated or unreadable"); }
  template <typename T> T pod() {
    T v{};
    is.read(reinterpret_cast<char*>(&v), sizeof v);
    check();
    return v;
  }
  std::uint64_t count(std::uint64_t limit) {
    const auto n = pod<std::uint64_t>();
    require(n <= limit, "checkpoint '", name, "' is corrupt (array length ", n, ")");
    return n;
  }
  template <typename T> std::vector<T> vec() {
    std::vector<T> v(count(1u << 28));
    is.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
    check();
    return v;
  }
  void mat(Eigen::Matrix2Xd& m) {
    const auto n = count(1u << 28);
    require(n % 2 == 0, "checkpoint '", name, "' is corrupt");
    m.resize(2, static_cast<Eigen::Index>(n / 2));
    is.read(reinterpret_cast<char*>(m.data()), static_cast<std::streamsize>(n * sizeof(double)));
    check();
  }
  void vecd(Eigen::VectorXd& v) {
    v.resize(static_cast<Eigen::Index>(count(1u << 28)));
    is.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(double)));
    check();
  }
  std::string str() {
    std::string s(count(4096), '\0');
    is.read(s.data(), static_cast<std::streamsize>(s.size()));
    check();
    return s;
  }
  CoupledState state() {
    CoupledState s;
    auto& P = s.particles;
    mat(P.position_m);
    mat(P.velocity_m_s);
    vecd(P.pressure_Pa);
    vecd(P.number_density);
    vecd(P.density_kg_m3);
    vecd(P.viscosity_Pa_s);
    P.type = vec<mps::ParticleType>();
    P.phase = vec<mps::Phase>();
    s.membrane = vec<int>();
    s.marker = pod<int>();
    s.step = pod<long>();
    s.time_s = pod<double>();
    s.area0_m2 = pod<double>();
    s.inner_count = pod<int>();
    s.transmural_pressure_Pa = pod<double>();
    const auto n = static_cast<std::size_t>(P.position_m.cols());
    auto sized = [n](const auto& v) { return static_cast<std::size_t>(v.size()) == n; };
    require(P.type.size() == n && P.phase.size() == n && sized(P.pressure_Pa) && sized(P.number_density) &&
                sized(P.density_kg_m3) && sized(P.viscosity_Pa_s) && P.velocity_m_s.cols() == P.position_m.cols() &&
                !s.membrane.empty() && s.marker >= 0 && static_cast<std::size_t>(s.marker) < s.membrane.size() &&
                std::all_of(s.membrane.begin(), s.membrane.end(),
                            [n](int i) { return i >= 0 && static_cast<std::size_t>(i) < n; }),
            "checkpoint '", name, "' is inconsistent");
    return s;
  }
};

} // namespace

void write_checkpoint(const std::filesystem::path& dir, const Checkpoint& c) {
  write_atomically(dir / checkpoint_file, [&](const std::filesystem::path& tmp) {
    std::ofstream os(tmp, std::ios::binary);
    Writer w{os};
    os.write(magic, sizeof magic);
    w.pod(c.case_hash);
    w.state(c.state);
    w.pod(c.next_output);
    w.pod(c.next_checkpoint);
    w.pod(c.angles_bytes);
    w.pod(static_cast<std::uint64_t>(c.snapshots.size()));
    for (const auto& sn : c.snapshots) {
      w.pod(sn.time_s);
      w.str(sn.file);
    }
    for (const auto* source : {&c.factors.pending, &c.factors.block, &c.factors.ldlt}) {
      w.pod(static_cast<std::uint8_t>(source->has_value()));
      if (*source) {
        w.state((*source)->state);
        w.pod((*source)->dt_s);
      }
    }
    os.write(magic, sizeof magic); // trailer: a complete file ends with the magic again
    ensure_numerics(os.good(), "writing checkpoint ", tmp.string(), " failed");
  });
}

Checkpoint read_checkpoint(const std::filesystem::path& dir, std::uint64_t expected_hash) {
  const auto path = dir / checkpoint_file;
  require(std::filesystem::is_regular_file(path), "--restart ", dir.string(), ": no ", checkpoint_file, " there");
  std::ifstream is(path, std::ios::binary);
  Reader r{is, path.string()};
  char head[8] = {};
  is.read(head, sizeof head);
  const bool format1 = is.good() && std::memcmp(head, magic_format1, sizeof magic_format1) == 0;
  const bool format2 = is.good() && std::memcmp(head, magic_format2, sizeof magic_format2) == 0;
  require(is.good() && (format1 || format2 || std::memcmp(head, magic, sizeof magic) == 0), "'", path.string(),
          "' is not an rbc-run checkpoint");
  Checkpoint c;
  c.case_hash = r.pod<std::uint64_t>();
  require(c.case_hash == expected_hash, "--restart ", dir.string(), ": the checkpoint was written by another case "
          "or shape (hash ", c.case_hash, ", this case ", expected_hash, "); refusing to continue it");
  c.state = r.state();
  c.next_output = r.pod<long>();
  c.next_checkpoint = r.pod<long>();
  c.angles_bytes = r.pod<std::uintmax_t>();
  const auto ns = r.count(1u << 24);
  for (std::uint64_t k = 0; k < ns; ++k) {
    const double t = r.pod<double>();
    c.snapshots.push_back({t, r.str()});
  }
  if (!format1) {
    std::vector<std::optional<FactorSource>*> sources{&c.factors.pending};
    if (!format2) sources.insert(sources.end(), {&c.factors.block, &c.factors.ldlt});
    for (auto* source : sources) {
      const auto present = r.pod<std::uint8_t>();
      require(present <= 1, "checkpoint '", path.string(), "' is corrupt (factor source flag ", int{present}, ")");
      if (!present) continue;
      CoupledState state = r.state();
      const double dt = r.pod<double>();
      require(std::isfinite(dt) && dt > 0 && state.particles.type == c.state.particles.type &&
                  state.membrane == c.state.membrane,
              "checkpoint '", path.string(), "' is corrupt (a factor source does not match the state)");
      *source = FactorSource{std::move(state), dt};
    }
  }
  char tail[8] = {};
  is.read(tail, sizeof tail);
  require(is.good() && std::memcmp(tail, head, sizeof head) == 0, "checkpoint '", path.string(), "' is truncated");
  return c;
}

} // namespace rbc::coupled
