#pragma once
// Temporary files of the test suites (test_support.hpp for the library's
// suites, cli_support.hpp for the program's): gtest and the standard
// library only.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <unistd.h>

namespace dec::test {

/// A path in a temporary directory of this process's own, so that
/// parallel test runs do not collide.
inline std::string temp_path(const std::string& name) {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d =
        std::filesystem::path(::testing::TempDir()) / ("dec_tests_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return (dir / name).string();
}

/// Writes `content` to temp_path(name); returns the path.
inline std::string write_temp(const std::string& name, const std::string& content) {
  const std::string path = temp_path(name);
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

/// The whole file, bytes as they are.
inline std::string read_whole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace dec::test
