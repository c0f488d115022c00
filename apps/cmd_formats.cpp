// `dec formats`: the mesh formats this build reads and writes, with their
// extensions (the optional components add theirs).

#include "commands.hpp"

#include <dec/io/mesh_io.hpp>

#include <iostream>

namespace dec::cli {

Run add_formats(CLI::App& app) {
  auto* cmd = app.add_subcommand("formats", "List the mesh formats this build reads and writes");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "Print one JSON document (docs/cli-json.md)");
  return [=] {
    const auto readable = io::readable_formats();
    const auto writable = io::writable_formats();
    if (*json) {
      print_json({{"schema", schema}, {"command", "formats"}, {"read", readable}, {"write", writable}});
      return 0;
    }
    std::cout << "read:";
    for (const auto& f : readable) std::cout << " " << f;
    std::cout << "\nwrite:";
    for (const auto& f : writable) std::cout << " " << f;
    std::cout << "\n";
    return 0;
  };
}

}  // namespace dec::cli
