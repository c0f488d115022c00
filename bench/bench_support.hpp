#pragma once
// What the solver benchmarks share: which BLAS the process runs on
// (CHOLMOD's speed depends on it).

#include <dlfcn.h>

#include <fstream>
#include <set>
#include <string>

namespace dec::bench {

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
