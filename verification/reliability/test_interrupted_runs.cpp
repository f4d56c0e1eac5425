// Interrupted runs of the real rbc-run executable (issue 8), on a tiny case (10 x 8 um channel,
// 48-particle cell, 30 steps of fixed dt):
//  - SIGTERM / SIGINT: a checkpoint is written, the exit is orderly with the shell's status for
//    the signal (128 + N), membrane.pvd, fluid.pvd (every file they name, opened with VTK's XML
//    readers) and angles.csv are readable, and --restart continues to exactly what an
//    uninterrupted run to the same end writes;
//  - kill -9 at several points (also during restarted runs): after each kill the .pvd and .csv
//    are readable up to the last output, and the final restart reproduces the uninterrupted run
//    byte for byte (angles.csv) and value for value (the last membrane snapshot).
// Each compares with an uninterrupted run of its own to the same end; ReferenceRun checks that
// such a run writes every step and readable series.
#include <gtest/gtest.h>

#include <vtkCallbackCommand.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUtilities.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path root = RBC_RELIABILITY_DIR;
const fs::path reference_dir = root / "reference";

/// The tiny case: 25 x 20 lattice, dt fixed by dt_max_s (Courant step 4e-5 s is larger), so
/// 30 steps of gamma_t 0.025 reach end_gamma_t = 0.75; checkpoints every 4 steps.
/// `factors`: the solver keys of the run, "key=value" pairs separated by spaces (how the
/// preconditioner's factors are renewed: every 2 steps on the solver's thread, or in the background,
/// and which factor).
std::vector<std::string> case_args(const fs::path& out, const std::string& end_gamma_t = "0.75",
                                   const std::string& factors = "refactor_every_steps=2") {
  std::vector<std::string> a{RBC_RUN,
                             "--shape", RBC_SHAPE,
                             "--set", "channel_length_m=1e-5",
                             "--set", "channel_height_m=8e-6",
                             "--set", "dt_max_s=1e-5",
                             "--set", "checkpoint_every_gamma_t=0.1",
                             "--set", "output_every_gamma_t=0.1",
                             "--set", "end_gamma_t=" + end_gamma_t,
                             "--set", "progress_every_s=1000",
                             "--out", out.string()};
  std::istringstream sets(factors);
  for (std::string set; sets >> set;) a.insert(a.end(), {"--set", set});
  return a;
}

std::vector<std::string> restart_args(const fs::path& dir, const std::string& end_gamma_t = "0.75",
                                      const std::string& factors = "refactor_every_steps=2") {
  auto a = case_args(dir, end_gamma_t, factors);
  a.push_back("--restart");
  a.push_back(dir.string());
  return a;
}

/// fork/exec with stdout+stderr appended to `log`; `blocked`: a signal the child starts with
/// blocked, as under a parent that blocks it (the mask is inherited through exec).
pid_t spawn(const std::vector<std::string>& args, const fs::path& log, int blocked = 0) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    if (blocked != 0) {
      sigset_t set;
      sigemptyset(&set);
      sigaddset(&set, blocked);
      ::sigprocmask(SIG_BLOCK, &set, nullptr);
    }
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

/// Waits for the child; returns its wait status, or kills it and fails after `timeout_s`.
int wait_for(pid_t pid, double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_s) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      ADD_FAILURE() << "rbc-run did not finish within " << timeout_s << " s";
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return status;
}

std::string describe(int status) {
  std::ostringstream os;
  if (WIFEXITED(status)) os << "exit code " << WEXITSTATUS(status);
  else if (WIFSIGNALED(status)) os << "killed by signal " << WTERMSIG(status);
  else os << "status " << status;
  return os.str();
}

std::string read_text(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t data_rows(const fs::path& angles) {
  if (!fs::exists(angles)) return 0;
  const std::string t = read_text(angles);
  std::size_t lines = 0;
  for (char c : t) lines += c == '\n';
  return lines > 0 ? lines - 1 : 0;
}

/// Polls until `ready()` holds (the child still running), then sends `sig`. Returns false if
/// the child ended first.
template <typename Ready> bool signal_when(pid_t pid, int sig, Ready ready, double timeout_s = 300) {
  const auto t0 = std::chrono::steady_clock::now();
  while (!ready()) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      ADD_FAILURE() << "rbc-run ended (" << describe(status) << ") before the signal could be sent";
      return false;
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_s) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, sig);
  return true;
}

/// The signal lines of /proc/PID/status (blocked, ignored, caught masks), for a failure message:
/// they tell a signal the process never saw from one it saw and did not act on.
std::string signal_masks(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line, masks;
  while (std::getline(in, line))
    if (line.rfind("SigBlk", 0) == 0 || line.rfind("SigIgn", 0) == 0 || line.rfind("SigCgt", 0) == 0)
      masks += line + "  ";
  return masks.empty() ? "(no /proc status)" : masks;
}

/// Turns VTK error output into a test failure flag.
struct VtkErrorFlag {
  bool raised = false;
  vtkNew<vtkCallbackCommand> callback;
  VtkErrorFlag() {
    callback->SetClientData(this);
    callback->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
      static_cast<VtkErrorFlag*>(self)->raised = true;
    });
  }
};

/// Every DataSet named by a .pvd, read with the matching VTK reader: the number of snapshots.
template <typename Reader> std::size_t check_series(const fs::path& dir, const std::string& pvd, const char* field) {
  const fs::path file = dir / pvd;
  EXPECT_TRUE(fs::exists(file)) << file;
  vtkSmartPointer<vtkXMLDataElement> root_element;
  root_element.TakeReference(vtkXMLUtilities::ReadElementFromFile(file.c_str()));
  EXPECT_NE(root_element, nullptr) << file << " is not readable XML";
  if (!root_element) return 0;
  EXPECT_STREQ(root_element->GetAttribute("type"), "Collection") << file;
  vtkXMLDataElement* collection = root_element->FindNestedElementWithName("Collection");
  EXPECT_NE(collection, nullptr) << file;
  if (!collection) return 0;
  std::size_t n = 0;
  for (int k = 0; k < collection->GetNumberOfNestedElements(); ++k) {
    const char* name = collection->GetNestedElement(k)->GetAttribute("file");
    EXPECT_NE(name, nullptr) << file << " DataSet " << k;
    if (!name) continue;
    const fs::path data = dir / name;
    EXPECT_TRUE(fs::exists(data)) << file << " names " << data << ", which does not exist";
    VtkErrorFlag flag;
    vtkNew<Reader> reader;
    reader->AddObserver(vtkCommand::ErrorEvent, flag.callback);
    reader->SetFileName(data.c_str());
    reader->Update();
    EXPECT_FALSE(flag.raised) << "VTK could not read " << data;
    auto* out = reader->GetOutput();
    EXPECT_GT(out->GetNumberOfPoints(), 0) << data;
    vtkDataArray* a = out->GetPointData()->GetArray(field);
    EXPECT_NE(a, nullptr) << data << " has no " << field;
    if (a)
      for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
        for (int c = 0; c < a->GetNumberOfComponents(); ++c)
          if (!std::isfinite(a->GetComponent(i, c))) {
            ADD_FAILURE() << data << ": " << field << " not finite at point " << i;
            return n;
          }
    ++n;
  }
  return n;
}

/// angles.csv: the header and complete, finite rows of as many columns. Returns the row count.
std::size_t check_angles(const fs::path& dir) {
  const std::string text = read_text(dir / "angles.csv");
  EXPECT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n') << "angles.csv ends in a partial row";
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("t_s,gamma_t,phi_LA_rad,phi_Mem_rad,", 0), 0u) << line;
  EXPECT_TRUE(line.ends_with(",dt_s,taylor_deformation")) << line;
  const int header_columns = 1 + static_cast<int>(std::count(line.begin(), line.end(), ','));
  std::size_t rows = 0;
  double last_gamma_t = -1;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string field;
    int columns = 0;
    while (std::getline(row, field, ',')) {
      char* end = nullptr;
      const double v = std::strtod(field.c_str(), &end);
      EXPECT_TRUE(end != field.c_str() && *end == '\0' && std::isfinite(v)) << "row " << rows << ": '" << field << "'";
      if (columns == 1) {
        EXPECT_GT(v, last_gamma_t) << "gamma_t not increasing at row " << rows;
        last_gamma_t = v;
      }
      ++columns;
    }
    EXPECT_EQ(columns, header_columns) << "row " << rows << ": " << line;
    ++rows;
  }
  return rows;
}

/// The outputs a reader (ParaView, rbc-analyze) would open, all readable. After a kill -9 the
/// two series may differ by the one snapshot whose membrane.pvd was rewritten but not yet its
/// fluid.pvd (two files cannot be renamed into place at once); after a clean exit they agree.
enum class Ending { clean, killed };
void check_readable(const fs::path& dir, Ending ending = Ending::clean) {
  SCOPED_TRACE(dir.string());
  const std::size_t rows = check_angles(dir);
  const std::size_t membranes = check_series<vtkXMLPolyDataReader>(dir, "membrane.pvd", "spring_force_N");
  const std::size_t fluids = check_series<vtkXMLUnstructuredGridReader>(dir, "fluid.pvd", "pressure_Pa");
  EXPECT_GE(rows, 1u);
  EXPECT_GE(membranes, 1u);
  if (ending == Ending::clean) {
    EXPECT_EQ(membranes, fluids);
  } else {
    EXPECT_TRUE(membranes == fluids || membranes == fluids + 1) << membranes << " membrane vs " << fluids
                                                                 << " fluid snapshots";
    if (membranes != fluids) std::cout << "kill -9 fell between membrane.pvd and fluid.pvd\n";
  }
}

/// Last membrane snapshot's points and spring forces, for comparing runs.
std::vector<double> last_membrane(const fs::path& dir) {
  vtkSmartPointer<vtkXMLDataElement> e;
  e.TakeReference(vtkXMLUtilities::ReadElementFromFile((dir / "membrane.pvd").c_str()));
  auto* c = e->FindNestedElementWithName("Collection");
  const char* name = c->GetNestedElement(c->GetNumberOfNestedElements() - 1)->GetAttribute("file");
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName((dir / name).c_str());
  reader->Update();
  std::vector<double> v;
  auto* poly = reader->GetOutput();
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    double p[3];
    poly->GetPoint(i, p);
    v.insert(v.end(), p, p + 3);
  }
  vtkDataArray* f = poly->GetPointData()->GetArray("spring_force_N");
  for (vtkIdType i = 0; f && i < f->GetNumberOfTuples(); ++i) v.push_back(f->GetComponent(i, 0));
  return v;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// `dir` continued by restarts against the uninterrupted `ref_dir`. A difference is reported by
/// its first row, so the message tells a restart that went astray (first difference after the
/// interruption) from two fresh runs that differ (before it).
void expect_same_as(const fs::path& dir, const fs::path& ref_dir) {
  const std::string ref = read_text(ref_dir / "angles.csv");
  const std::string got = read_text(dir / "angles.csv");
  ASSERT_FALSE(ref.empty()) << "no uninterrupted run in " << ref_dir;
  if (got != ref) {
    const auto g = lines_of(got), r = lines_of(ref);
    std::size_t k = 0;
    while (k < g.size() && k < r.size() && g[k] == r[k]) ++k;
    ADD_FAILURE() << dir << "/angles.csv differs from the uninterrupted run, first at line " << k + 1 << " of "
                  << g.size() << " (uninterrupted: " << r.size() << ")\n  interrupted:   "
                  << (k < g.size() ? g[k] : "(end)") << "\n  uninterrupted: " << (k < r.size() ? r[k] : "(end)")
                  << "\nrun.log:\n" << read_text(dir / "run.log");
  }
  EXPECT_EQ(read_text(dir / "membrane.pvd"), read_text(ref_dir / "membrane.pvd"));
  EXPECT_EQ(read_text(dir / "fluid.pvd"), read_text(ref_dir / "fluid.pvd"));
  EXPECT_EQ(last_membrane(dir), last_membrane(ref_dir)) << "last membrane snapshot differs";
  // angles.csv has 10 significant digits and the snapshots single-precision points: the final
  // checkpoint holds the state in native doubles, so equal bytes mean a bitwise equal run.
  EXPECT_TRUE(read_text(dir / "checkpoint.bin") == read_text(ref_dir / "checkpoint.bin"))
      << "the final checkpoints differ: the runs are not bitwise equal";
}

/// gamma_t of the last row of angles.csv.
double last_gamma_t_of(const fs::path& dir) {
  std::istringstream in(read_text(dir / "angles.csv"));
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  std::istringstream row(last);
  std::string t_s, gamma_t;
  std::getline(row, t_s, ',');
  std::getline(row, gamma_t, ',');
  return std::strtod(gamma_t.c_str(), nullptr);
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = root / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// end_gamma_t ten steps (of gamma_t 0.025) past the last row of dir's angles.csv.
std::string ten_steps_past(const fs::path& dir) {
  std::ostringstream end;
  end.precision(3);
  end << std::fixed << last_gamma_t_of(dir) + 10 * 0.025;
  return end.str();
}

/// Runs the case uninterrupted to `end_gamma_t` into a folder of its own and compares with dir.
void expect_same_as_uninterrupted_run(const fs::path& dir, const std::string& end_gamma_t, const fs::path& log,
                                      const std::string& factors = "refactor_every_steps=2") {
  const fs::path uninterrupted = fresh_dir(dir.filename().string() + "_uninterrupted");
  const int status = wait_for(spawn(case_args(uninterrupted, end_gamma_t, factors), log), 300);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << describe(status) << "\n" << read_text(log);
  expect_same_as(dir, uninterrupted);
}

std::size_t leftover_temporaries(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    n += e.path().filename().string().find(".tmp") != std::string::npos;
  return n;
}

} // namespace

TEST(ReferenceRun, Uninterrupted) {
  fs::remove_all(reference_dir);
  fs::create_directories(reference_dir);
  const pid_t pid = spawn(case_args(reference_dir), root / "reference.log");
  const int status = wait_for(pid, 300);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << describe(status) << "\n" << read_text(root / "reference.log");
  EXPECT_EQ(check_angles(reference_dir), 31u); // step 0 and 30 steps
  check_readable(reference_dir);
}

/// A stop signal, and whether rbc-run starts with it blocked (inherited from a parent that
/// blocks it): rbc-run unblocks SIGTERM and SIGINT, so both cases stop the same way.
struct Stop {
  int sig;
  bool blocked_by_parent;
};
void PrintTo(const Stop& s, std::ostream* os) { *os << s.sig << (s.blocked_by_parent ? " blocked" : ""); }

class StopSignal : public ::testing::TestWithParam<Stop> {};

TEST_P(StopSignal, WritesCheckpointExitsWithTheSignalsStatusAndRestartsExactly) {
  const int sig = GetParam().sig;
  const bool blocked = GetParam().blocked_by_parent;
  const fs::path dir = fresh_dir(std::string("signal_") + std::to_string(sig) + (blocked ? "_blocked" : ""));
  const fs::path log = dir.parent_path() / (dir.filename().string() + ".log");
  fs::remove(log);
  // What this test process inherited: a CI harness that blocks a signal passes the block on to
  // every rbc-run spawned here.
  std::cout << "this test process: " << signal_masks(::getpid()) << "\n";
  // The run is set far longer than the test lets it go (1000 steps, ~20 s), so the signal always
  // reaches a running process. Its end does not enter the case hash.
  const pid_t pid = spawn(case_args(dir, "25"), log, blocked ? sig : 0);
  std::string masks;
  std::size_t rows_at_signal = 0;
  ASSERT_TRUE(signal_when(pid, sig, [&] {
    rows_at_signal = data_rows(dir / "angles.csv");
    if (rows_at_signal < 10) return false;
    masks = signal_masks(pid);
    return true;
  }));
  const int status = wait_for(pid, 120);
  SCOPED_TRACE("signal " + std::to_string(sig) + " sent at row " + std::to_string(rows_at_signal) +
               "; rbc-run's masks then: " + masks);
  ASSERT_TRUE(WIFEXITED(status)) << describe(status) << "\n" << read_text(log);
  // Stopped early is not success (a batch system or CTest must not take it for a finished run),
  // and not a crash either: the status a shell gives a signal, after an orderly exit.
  EXPECT_EQ(WEXITSTATUS(status), 128 + sig) << read_text(log);
  EXPECT_NE(read_text(log).find("stopped by signal " + std::to_string(sig) + " before end_gamma_t"), std::string::npos)
      << read_text(log);
  EXPECT_TRUE(fs::exists(dir / "checkpoint.bin"));
  const std::string run_log = read_text(dir / "run.log");
  EXPECT_NE(run_log.find("signal " + std::to_string(sig) + ": checkpoint written"), std::string::npos) << run_log;
  EXPECT_EQ(run_log.find("done:"), std::string::npos) << "the run was meant to be interrupted";
  if (blocked) {
    EXPECT_NE(run_log.find("signal " + std::to_string(sig) + " was blocked"), std::string::npos) << run_log;
  }
  const std::size_t rows = check_angles(dir);
  EXPECT_GE(rows, 11u);
  EXPECT_LT(rows, 1001u);
  check_readable(dir);
  EXPECT_EQ(leftover_temporaries(dir), 0u);

  // Continue in place to ten steps past the stop: the same as an uninterrupted run to that end.
  const std::string end = ten_steps_past(dir);
  const int again = wait_for(spawn(restart_args(dir, end), log), 300);
  ASSERT_TRUE(WIFEXITED(again) && WEXITSTATUS(again) == 0) << describe(again) << "\n" << read_text(log);
  check_readable(dir);
  EXPECT_EQ(check_angles(dir), rows + 10);
  expect_same_as_uninterrupted_run(dir, end, log);
}

INSTANTIATE_TEST_SUITE_P(TermAndInt, StopSignal,
                         ::testing::Values(Stop{SIGTERM, false}, Stop{SIGINT, false}, Stop{SIGTERM, true}),
                         [](const auto& info) {
                           return std::string(info.param.sig == SIGTERM ? "SIGTERM" : "SIGINT") +
                                  (info.param.blocked_by_parent ? "_blocked_by_parent" : "");
                         });

TEST(KillNine, OutputsReadableAfterEachKillAndRestartReproducesTheRun) {
  const fs::path dir = fresh_dir("kill9");
  const fs::path log = root / "kill9.log";
  fs::remove(log);
  // Kill the first run after its first checkpoint, then kill two restarted runs a few steps in.
  // The runs are set far longer than that (1000 steps), so each kill reaches a running process
  // however late a loaded machine lets this poll see its row.
  const std::string long_end = "25";
  const std::size_t kill_after_rows[] = {7, 14, 21};
  int kills = 0;
  for (std::size_t k = 0; k < std::size(kill_after_rows); ++k) {
    const bool first = k == 0;
    const std::size_t rows_at_start = data_rows(dir / "angles.csv");
    const pid_t pid = spawn(first ? case_args(dir, long_end) : restart_args(dir, long_end), log);
    ASSERT_TRUE(signal_when(pid, SIGKILL, [&] {
      const std::size_t r = data_rows(dir / "angles.csv");
      // a restart first truncates angles.csv to its checkpoint, then grows it again
      return fs::exists(dir / "checkpoint.bin") && r >= kill_after_rows[k] && (first || r != rows_at_start);
    })) << "kill " << k;
    const int status = wait_for(pid, 60);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << describe(status);
    ++kills;
    SCOPED_TRACE("after kill -9 number " + std::to_string(kills));
    check_readable(dir, Ending::killed);
  }
  std::cout << "temporary files left by the kills: " << leftover_temporaries(dir) << "\n";
  // Finish ten steps past the last row written, and compare with an uninterrupted run to there.
  const std::string end = ten_steps_past(dir);
  const int status = wait_for(spawn(restart_args(dir, end), log), 300);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << describe(status) << "\n" << read_text(log);
  check_readable(dir);
  expect_same_as_uninterrupted_run(dir, end, log);
}

TEST(BackgroundFactorisation, RestartAfterKillReproducesTheRun) {
  // With the factors made on a second thread (background_factorisation.hpp) a checkpoint must also
  // carry the predicted state the next factors come from: killed after its second checkpoint and
  // continued, the run is bitwise the uninterrupted one.
  const std::string factors = "background_refactor_every_steps=2";
  const fs::path dir = fresh_dir("background_kill9");
  const fs::path log = root / "background_kill9.log";
  fs::remove(log);
  const pid_t pid = spawn(case_args(dir, "25", factors), log);
  ASSERT_TRUE(signal_when(pid, SIGKILL, [&] { return fs::exists(dir / "checkpoint.bin") && data_rows(dir / "angles.csv") >= 9; }));
  const int killed = wait_for(pid, 60);
  ASSERT_TRUE(WIFSIGNALED(killed) && WTERMSIG(killed) == SIGKILL) << describe(killed);
  check_readable(dir, Ending::killed);
  const std::string end = ten_steps_past(dir);
  const int status = wait_for(spawn(restart_args(dir, end, factors), log), 300);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << describe(status) << "\n" << read_text(log);
  check_readable(dir);
  expect_same_as_uninterrupted_run(dir, end, log, factors);
}

/// Continued from the checkpoint a finished run writes at its last step (not one where the factors are
/// renewed), to a later end: bitwise the run made to that end at once.
class ContinuedRun : public ::testing::TestWithParam<std::string> {};

TEST_P(ContinuedRun, FromTheFinalCheckpointIsTheLongerRun) {
  const std::string factors = GetParam();
  std::string name = factors;
  std::replace_if(name.begin(), name.end(), [](char c) { return c == '=' || c == ' '; }, '_');
  const fs::path dir = fresh_dir("continued_" + name);
  const fs::path log = dir.parent_path() / (dir.filename().string() + ".log");
  fs::remove(log);
  // 31 steps of gamma_t 0.025: step 31 renews no factors (every 2 steps, or every 10 with ldlt).
  const int first = wait_for(spawn(case_args(dir, "0.775", factors), log), 300);
  ASSERT_TRUE(WIFEXITED(first) && WEXITSTATUS(first) == 0) << describe(first) << "\n" << read_text(log);
  ASSERT_EQ(check_angles(dir), 32u);
  const int again = wait_for(spawn(restart_args(dir, "1.025", factors), log), 300);
  ASSERT_TRUE(WIFEXITED(again) && WEXITSTATUS(again) == 0) << describe(again) << "\n" << read_text(log);
  EXPECT_EQ(check_angles(dir), 42u);
  expect_same_as_uninterrupted_run(dir, "1.025", log, factors);
}

INSTANTIATE_TEST_SUITE_P(Factors, ContinuedRun,
                         ::testing::Values("refactor_every_steps=2", "background_refactor_every_steps=2",
                                           "coupled_preconditioner=ldlt",
                                           "background_refactor_every_steps=2 block_velocity_factor=scalar"),
                         [](const auto& info) {
                           const std::string& p = info.param;
                           if (p.find("scalar") != std::string::npos) return std::string("ScalarVelocityFactorInTheBackground");
                           return p[0] == 'r'   ? std::string("OnTheSolversThread")
                                  : p[0] == 'b' ? std::string("InTheBackground")
                                                : std::string("LdltFactor");
                         });

// ---- Numerical health: injected faults stop the run with a diagnostic (exit 3) and readable output ----
struct Fault {
  const char* name;
  std::vector<std::string> sets;
  const char* diagnostic;     ///< in the terminal output
  const char* log_diagnostic; ///< in run.log
};
void PrintTo(const Fault& f, std::ostream* os) { *os << f.name; }

class InjectedFault : public ::testing::TestWithParam<Fault> {};

TEST_P(InjectedFault, StopsWithDiagnosticAndReadableOutput) {
  const Fault& f = GetParam();
  const fs::path dir = fresh_dir(std::string("fault_") + f.name);
  const fs::path log = root / (std::string("fault_") + f.name + ".log");
  fs::remove(log);
  auto args = case_args(dir);
  for (const auto& s : {"end_gamma_t=50", "max_steps=200"}) args.insert(args.end(), {"--set", s});
  for (const auto& s : f.sets) args.insert(args.end(), {"--set", s});
  const int status = wait_for(spawn(args, log), 300);
  const std::string terminal = read_text(log);
  ASSERT_TRUE(WIFEXITED(status)) << describe(status) << "\n" << terminal;
  EXPECT_EQ(WEXITSTATUS(status), 3) << "a numerical failure exits with 3\n" << terminal;
  EXPECT_NE(terminal.find("rbc-run: numerical failure: "), std::string::npos) << terminal;
  EXPECT_NE(terminal.find(f.diagnostic), std::string::npos) << terminal;
  const std::string run_log = read_text(dir / "run.log");
  EXPECT_NE(run_log.find(f.log_diagnostic), std::string::npos) << "run.log lacks the diagnostic:\n" << run_log;
  EXPECT_EQ(run_log.find("done:"), std::string::npos);
  check_readable(dir);
}

INSTANTIATE_TEST_SUITE_P(
    Faults, InjectedFault,
    ::testing::Values(
        // k_L = 1e3 N: the coupled system is too ill-conditioned for the solve to converge.
        Fault{"absurdly_stiff_membrane", {"k_b_N=1e-3", "kl_over_kb=1e6"}, "coupled solve: relative residual",
              "numerical failure: coupled solve"},
        // A membrane without elasticity (k_L/k_B = 1e-6, Ca_B = 1e6) in fast shear at Courant 2:
        // its particles drift apart and fluid crosses it within a few tens of steps.
        Fault{"membrane_without_elasticity",
              {"kl_over_kb=1e-6", "ca_b=1e6", "wall_speed_m_s=1", "courant=2", "dt_max_s=1"},
              "membrane or wall penetration / area loss", "stopped: "}),
    [](const auto& info) { return std::string(info.param.name); });
