#pragma once
// What the benchmarks share: timing, peak memory, and which BLAS the
// process runs on (CHOLMOD's speed depends on it).

#include <dlfcn.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include <fstream>
#include <set>
#include <string>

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

}  // namespace dec::bench
