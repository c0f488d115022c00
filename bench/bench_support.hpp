#pragma once
// What the benchmarks share: timing, peak memory, which BLAS the process
// runs on (CHOLMOD's speed depends on it), and their argument check.

#include <dlfcn.h>
#include <sys/resource.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace dec::bench {

using Clock = std::chrono::steady_clock;
inline double seconds(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }
inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
/// Peak resident memory of this process so far, bytes.
inline long peak_rss() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss * 1024L;
}

// The BLAS/LAPACK libraries mapped into this process, and OpenBLAS's
// own configuration string when it is the one loaded.
inline std::string blas_in_use() {
  std::set<std::string> libraries;
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const auto slash = line.find('/');
    if (slash == std::string::npos) continue;
    const std::string path = line.substr(slash);
    if (path.find("blas") != std::string::npos || path.find("lapack") != std::string::npos) libraries.insert(path);
  }
  std::string out;
  for (const std::string& l : libraries) out += "  mapped: " + l + "\n";
  using Config = char* (*)();
  if (auto config = reinterpret_cast<Config>(dlsym(RTLD_DEFAULT, "openblas_get_config")))
    out += std::string("  openblas_get_config(): ") + config() + "\n";
  return out;
}

/// The positional arguments of a benchmark, each with its default and
/// range. A missing one takes its default; -h or --help prints the usage
/// line and exits 0; one that is not a number of its range (std::atoi read
/// "--help" as 0, and box(0) threw out of main) prints why and the usage
/// line on stderr and exits 2.
class Arguments {
 public:
  /// @param usage e.g. "bench_geometry [N=56 (1..400)] [REPS=4 (2..1000)]"
  Arguments(int argc, char** argv, std::string usage) : argc_(argc), argv_(argv), usage_(std::move(usage)) {
    for (int i = 1; i < argc; ++i)
      if (std::strcmp(argv[i], "-h") == 0 || std::strcmp(argv[i], "--help") == 0) {
        std::printf("usage: %s\n", usage_.c_str());
        std::exit(0);
      }
  }
  int count() const { return argc_ - 1; }
  /// argv[position] (1-based) as an integer in [low, high], else `fallback` when absent.
  long long integer(int position, long long fallback, long long low, long long high) const {
    if (position >= argc_) return fallback;
    const char* text = argv_[position];
    const char* end = text + std::strlen(text);
    long long value = 0;
    const auto [ptr, error] = std::from_chars(text, end, value);
    const std::string range = "is not in " + std::to_string(low) + ".." + std::to_string(high);
    if (error == std::errc::result_out_of_range && ptr == end) fail(position, range);  // beyond long long
    if (error != std::errc() || ptr != end || *text == '\0') fail(position, "is not an integer");
    if (value < low || value > high) fail(position, range);
    return value;
  }
  /// argv[position] as a finite number in [low, high], else `fallback` when absent.
  double number(int position, double fallback, double low, double high) const {
    if (position >= argc_) return fallback;
    const char* text = argv_[position];
    char* end = nullptr;
    const double value = std::strtod(text, &end);
    if (end == text || *end != '\0' || !std::isfinite(value)) fail(position, "is not a finite number");
    if (!(value >= low && value <= high)) fail(position, "is out of range");
    return value;
  }
  /// At most `most` arguments.
  void at_most(int most) const {
    if (count() > most) fail(most + 1, "is one too many");
  }

 private:
  [[noreturn]] void fail(int position, const std::string& why) const {
    std::fprintf(stderr, "%s: argument %d '%s' %s\nusage: %s\n", argv_[0], position, argv_[position], why.c_str(),
                 usage_.c_str());
    std::exit(2);
  }
  int argc_;
  char** argv_;
  std::string usage_;
};

}  // namespace dec::bench
