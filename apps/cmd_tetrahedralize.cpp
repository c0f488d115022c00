// dec tetrahedralize: in progress (CGAL component).

#include "commands.hpp"

#include <dec/version.hpp>

#include <iostream>

namespace dec::cli {

Run add_tetrahedralize(CLI::App& app) {
  app.add_subcommand("tetrahedralize", "Tetrahedralise a closed surface (CGAL component)");
  return [] {
    std::cerr << "dec: error: tetrahedralize is not implemented yet\n";
    return 1;
  };
}

}  // namespace dec::cli
