// The output paths of the `dec` program (output_paths.hpp): a registry of
// the options that name outputs, checked together before a subcommand runs.

#include "output_paths.hpp"

#include <dec/error.hpp>
#include <dec/io/atomic_file.hpp>

#include <filesystem>
#include <map>
#include <vector>

namespace dec::cli {
namespace {

struct Output {
  CLI::Option* option;
  const std::string* path;
  bool folder;
  bool (*replaceable)(const std::string&);
};

std::vector<Output>& registry() {
  static std::vector<Output> outputs;
  return outputs;
}

// The name of `option` as typed on the command line ("--vtu" of
// "-o,--output,--vtu"), else its first name.
std::string typed_name(const CLI::Option& option, int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    for (const std::string& name : option.get_lnames()) {
      const std::string flag = "--" + name;
      if (arg == flag || arg.rfind(flag + "=", 0) == 0) return flag;
    }
    for (const std::string& name : option.get_snames()) {
      const std::string flag = "-" + name;
      if (arg.rfind(flag, 0) == 0 && arg.rfind("--", 0) != 0) return flag;
    }
  }
  return option.get_name();
}

// One spelling of a path for comparisons: "out/../a.csv" and "./a.csv" agree.
std::string canonical_text(const std::string& path) {
  std::error_code error;
  const std::filesystem::path p = std::filesystem::weakly_canonical(std::filesystem::absolute(path, error), error);
  return error ? path : p.string();
}

}  // namespace

CLI::Option* add_output_file(CLI::App* app, const std::string& names, std::string& path, const std::string& help) {
  CLI::Option* option = app->add_option(names, path, help);
  registry().push_back({option, &path, false, nullptr});
  return option;
}

CLI::Option* add_output_folder(CLI::App* app, const std::string& names, std::string& path, const std::string& help,
                               bool (*replaceable)(const std::string&)) {
  CLI::Option* option = app->add_option(names, path, help);
  registry().push_back({option, &path, true, replaceable});
  return option;
}

void check_outputs(int argc, const char* const* argv) {
  std::map<std::string, std::string> flag_of_path;  // outputs checked so far
  for (const Output& output : registry()) {
    if (output.option->count() == 0) continue;  // not given (or another subcommand's)
    const std::string& path = *output.path;
    const std::string flag = typed_name(*output.option, argc, argv);
    const std::string problem =
        output.folder ? io::cannot_write_folder(path, output.replaceable) : io::cannot_write_file(path);
    if (!problem.empty()) throw FileError((path.empty() ? "" : path + ": ") + flag + ": " + problem);
    std::error_code error;
    const auto status = std::filesystem::status(path, error);
    if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status) && !output.folder)
      continue;  // /dev/null twice is fine
    const auto [it, added] = flag_of_path.emplace(canonical_text(path), flag);
    if (!added) throw FileError(path + ": " + flag + ": " + it->second + " names the same file");
  }
}

}  // namespace dec::cli
