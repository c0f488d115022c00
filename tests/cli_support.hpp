#pragma once
// Running the `dec` program (DEC_CLI) as a user does, for the CLI suites
// (test_cli.cpp, test_cli_tetrahedralize.cpp): a subprocess without a
// shell, its exit status, stdout and stderr; and small meshes as file text.

#include "file_support.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace dec::test {

// The value at a JSON pointer ("/complex/euler_characteristic"), or null
// when it is missing (never the assertion of a const operator[]).
inline nlohmann::json at(const nlohmann::json& doc, const std::string& pointer) {
  const nlohmann::json::json_pointer p(pointer);
  return doc.contains(p) ? doc.at(p) : nlohmann::json();
}

struct Result {
  int status = -1;  // exit code, or −signal if killed by a signal
  std::string out, err;
};

/// Limits a run of DEC_CLI lives under (setrlimit in the child): a
/// largest file it may write, which makes every write past it fail with
/// EFBIG ("File too large"), as a full disk does, on any file system and
/// for root too; a largest address space, so that a runaway read fails
/// instead of taking the machine's memory; and a CPU time. Negative: no limit.
struct Limits {
  long long file_bytes = -1;
  long long address_space_bytes = -1;
  long long cpu_seconds = -1;  ///< past it the kernel sends SIGXCPU: a run that would hang ends, status −SIGXCPU
};

// The child of a limited run: only async-signal-safe calls until exec.
// SIGXFSZ is ignored (kept across exec), so a write past the file limit
// fails instead of killing the process.
[[noreturn]] inline void exec_limited(char** argv, const char* out_path, const char* err_path, const Limits& limits) {
  const int in = ::open("/dev/null", O_RDONLY);
  const int out = ::open(out_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int err = ::open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (in < 0 || out < 0 || err < 0) ::_exit(126);
  ::dup2(in, STDIN_FILENO);
  ::dup2(out, STDOUT_FILENO);
  ::dup2(err, STDERR_FILENO);
  ::signal(SIGXFSZ, SIG_IGN);
  const std::pair<int, long long> limit[] = {
      {RLIMIT_FSIZE, limits.file_bytes}, {RLIMIT_AS, limits.address_space_bytes}, {RLIMIT_CPU, limits.cpu_seconds}};
  for (const auto& [resource, bytes] : limit) {
    const rlimit l{static_cast<rlim_t>(bytes), static_cast<rlim_t>(bytes)};
    if (bytes >= 0 && ::setrlimit(resource, &l) != 0) ::_exit(126);
  }
  ::execv(argv[0], argv);
  ::_exit(127);
}

// Runs DEC_CLI with `args` (no shell), stdout and stderr captured through
// files (no pipe deadlock however much either stream holds); under
// `limits` through fork, setrlimit and exec (posix_spawn cannot set them).
inline Result run(const std::vector<std::string>& args, const Limits& limits = {}) {
  static std::atomic<int> counter{0};
  const std::string stem = temp_path(std::to_string(::getpid()) + "_" + std::to_string(counter++));
  const std::string out_path = stem + ".out", err_path = stem + ".err";

  std::vector<std::string> argv_storage{DEC_CLI};
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);

  Result r;
  pid_t pid = 0;
  if (limits.file_bytes >= 0 || limits.address_space_bytes >= 0 || limits.cpu_seconds >= 0) {
    pid = ::fork();
    if (pid == 0) exec_limited(argv.data(), out_path.c_str(), err_path.c_str(), limits);
    if (pid < 0) {
      ADD_FAILURE() << "fork: " << std::strerror(errno);
      return r;
    }
  } else {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) {
      ADD_FAILURE() << "cannot start " << DEC_CLI << ": " << std::strerror(spawned);
      return r;
    }
  }
  int wstatus = 0;
  while (::waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {
  }
  r.status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : WIFSIGNALED(wstatus) ? -WTERMSIG(wstatus) : -1;
  r.out = read_whole(out_path);
  r.err = read_whole(err_path);
  std::filesystem::remove(out_path);
  std::filesystem::remove(err_path);
  return r;
}

inline std::string show(const std::vector<std::string>& args, const Result& r) {
  std::ostringstream s;
  s << "dec";
  for (const auto& a : args) s << ' ' << a;
  s << "\n  exit status " << r.status << "\n  stdout: " << r.out << "\n  stderr: " << r.err;
  return s.str();
}

/// A successful run's stdout as JSON: expects status 0 and a JSON
/// document (a failure names the command); null when either is missing.
inline nlohmann::json json_of(const std::vector<std::string>& args, const Result& r) {
  EXPECT_EQ(r.status, 0) << show(args, r);
  if (r.status != 0) return nlohmann::json();
  try {
    return nlohmann::json::parse(r.out);
  } catch (const nlohmann::json::exception& e) {
    ADD_FAILURE() << "stdout is not JSON: " << e.what() << "\n" << show(args, r);
    return nlohmann::json();
  }
}

inline nlohmann::json run_json(const std::vector<std::string>& args) { return json_of(args, run(args)); }

// The error contract: exit 1, nothing on stdout, exactly one line on
// stderr, "dec: error: ..." containing every fragment.
inline void expect_one_line_error(const std::vector<std::string>& args, const std::vector<std::string>& fragments) {
  const Result r = run(args);
  EXPECT_EQ(r.status, 1) << show(args, r);
  EXPECT_EQ(r.out, "") << show(args, r);
  EXPECT_EQ(r.err.rfind("dec: error: ", 0), 0u) << show(args, r);
  ASSERT_FALSE(r.err.empty()) << show(args, r);
  EXPECT_EQ(r.err.back(), '\n') << show(args, r);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << show(args, r);
  for (const auto& f : fragments)
    EXPECT_NE(r.err.find(f), std::string::npos) << "stderr lacks '" << f << "'\n" << show(args, r);
}

// --- small meshes as file text (write_temp them) ------------------------------

// An annulus R0 ≤ r ≤ R1 in the plane z = 0 as OBJ text: `rings` + 1
// circles of m vertices (the inner first), quads split along a diagonal.
inline std::string annulus_obj(int m, int rings, double R0, double R1) {
  const double pi = 3.14159265358979323846;
  std::ostringstream s;
  s << std::setprecision(17);
  for (int r = 0; r <= rings; ++r)
    for (int k = 0; k < m; ++k) {
      const double radius = R0 + (R1 - R0) * r / rings, a = 2 * pi * k / m;
      s << "v " << radius * std::cos(a) << " " << radius * std::sin(a) << " 0\n";
    }
  for (int r = 0; r < rings; ++r)
    for (int k = 0; k < m; ++k) {
      const int a = r * m + k + 1, b = r * m + (k + 1) % m + 1, c = a + m, d = b + m;  // 1-based
      s << "f " << a << " " << c << " " << d << "\nf " << a << " " << d << " " << b << "\n";
    }
  return s.str();
}

// Two 3 × 3 grids of squares (16 vertices, 4 inside each) in one OBJ: the
// right one (x in [3, 6]) listed first among the vertices, the left one
// first among the faces.
inline std::string two_grids_obj() {
  std::ostringstream s;
  for (double x0 : {3.0, 0.0})
    for (int i = 0; i <= 3; ++i)
      for (int j = 0; j <= 3; ++j) s << "v " << x0 + i << " " << j << " 0\n";
  for (int base : {16, 0})
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const int p = base + 4 * i + j + 1;  // 1-based
        s << "f " << p << " " << p + 4 << " " << p + 5 << "\nf " << p << " " << p + 5 << " " << p + 1 << "\n";
      }
  return s.str();
}

}  // namespace dec::test
