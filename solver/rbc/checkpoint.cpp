#include "solver/rbc/checkpoint.hpp"

#include "solver/common/atomic_file.hpp"
#include "solver/common/error.hpp"

#include <cstring>
#include <fstream>

namespace rbc::coupled {
namespace {

constexpr char magic[8] = {'R', 'B', 'C', 'C', 'K', 'P', 'T', '1'};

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
};

} // namespace

void write_checkpoint(const std::filesystem::path& dir, const Checkpoint& c) {
  write_atomically(dir / checkpoint_file, [&](const std::filesystem::path& tmp) {
    std::ofstream os(tmp, std::ios::binary);
    Writer w{os};
    os.write(magic, sizeof magic);
    w.pod(c.case_hash);
    const auto& s = c.state;
    const auto& P = s.particles;
    w.mat(P.position_m);
    w.mat(P.velocity_m_s);
    w.mat(P.pressure_Pa);
    w.mat(P.number_density);
    w.mat(P.density_kg_m3);
    w.mat(P.viscosity_Pa_s);
    w.vec(P.type);
    w.vec(P.phase);
    w.vec(s.membrane);
    w.pod(s.marker);
    w.pod(s.step);
    w.pod(s.time_s);
    w.pod(s.area0_m2);
    w.pod(s.inner_count);
    w.pod(s.transmural_pressure_Pa);
    w.pod(c.next_output);
    w.pod(c.next_checkpoint);
    w.pod(c.angles_bytes);
    w.pod(static_cast<std::uint64_t>(c.snapshots.size()));
    for (const auto& sn : c.snapshots) {
      w.pod(sn.time_s);
      w.str(sn.file);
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
  require(is.good() && std::memcmp(head, magic, sizeof magic) == 0, "'", path.string(), "' is not an rbc-run checkpoint");
  Checkpoint c;
  c.case_hash = r.pod<std::uint64_t>();
  require(c.case_hash == expected_hash, "--restart ", dir.string(), ": the checkpoint was written by another case "
          "or shape (hash ", c.case_hash, ", this case ", expected_hash, "); refusing to continue it");
  auto& s = c.state;
  auto& P = s.particles;
  r.mat(P.position_m);
  r.mat(P.velocity_m_s);
  r.vecd(P.pressure_Pa);
  r.vecd(P.number_density);
  r.vecd(P.density_kg_m3);
  r.vecd(P.viscosity_Pa_s);
  P.type = r.vec<mps::ParticleType>();
  P.phase = r.vec<mps::Phase>();
  s.membrane = r.vec<int>();
  s.marker = r.pod<int>();
  s.step = r.pod<long>();
  s.time_s = r.pod<double>();
  s.area0_m2 = r.pod<double>();
  s.inner_count = r.pod<int>();
  s.transmural_pressure_Pa = r.pod<double>();
  c.next_output = r.pod<long>();
  c.next_checkpoint = r.pod<long>();
  c.angles_bytes = r.pod<std::uintmax_t>();
  const auto ns = r.count(1u << 24);
  for (std::uint64_t k = 0; k < ns; ++k) {
    const double t = r.pod<double>();
    c.snapshots.push_back({t, r.str()});
  }
  char tail[8] = {};
  is.read(tail, sizeof tail);
  require(is.good() && std::memcmp(tail, magic, sizeof magic) == 0, "checkpoint '", path.string(), "' is truncated");
  const auto n = static_cast<std::size_t>(P.position_m.cols());
  require(P.type.size() == n && P.phase.size() == n && static_cast<std::size_t>(P.pressure_Pa.size()) == n &&
              !s.membrane.empty(), "checkpoint '", path.string(), "' is inconsistent");
  return c;
}

} // namespace rbc::coupled
