// The `dec` command-line program: subcommands over the public API.

#include "commands.hpp"
#include "mesh_input.hpp"
#include "output_paths.hpp"

#include <dec/error.hpp>
#ifdef DEC_CLI_PETSC
#include <dec/petsc.hpp>
#endif

#include <cstdio>
#include <iostream>

int main(int argc, char** argv) {
#ifdef DEC_CLI_PETSC
  // Under mpirun every rank runs the whole command (the PETSc solvers
  // share the work); rank 0 speaks for them all. The files they write
  // are the same, each renamed into place whole.
  if (dec::petsc::launch_rank() != 0) {
    if (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr)) return 1;
  }
#endif
  CLI::App app{"dec: discrete exterior calculus on simplicial meshes"};
  app.require_subcommand(0, 1);
  dec::cli::Run run;
  try {
    dec::cli::register_component_formats();
  } catch (const std::exception& e) {
    std::cerr << "dec: error: " << e.what() << "\n";
    return 1;
  }
  const auto info = dec::cli::add_info(app);
  const auto generate = dec::cli::add_generate(app);
  const auto demo = dec::cli::add_demo(app);
  const auto verify = dec::cli::add_verify(app);
  const auto export_ = dec::cli::add_export(app);
  const auto tetrahedralize = dec::cli::add_tetrahedralize(app);
  const auto formats = dec::cli::add_formats(app);
  const auto harmonic = dec::cli::add_harmonic(app);
  const auto maxwell = dec::cli::add_maxwell(app);
  const auto transport = dec::cli::add_transport(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (app.get_subcommands().empty()) {
    std::cerr << app.help();
    return 2;
  }
  try {
    dec::cli::check_outputs(argc, argv);  // before any computation or output
    for (const auto* sub : app.get_subcommands()) {
      if (sub->get_name() == "info") return info();
      if (sub->get_name() == "generate") return generate();
      if (sub->get_name() == "demo") return demo();
      if (sub->get_name() == "verify") return verify();
      if (sub->get_name() == "export") return export_();
      if (sub->get_name() == "tetrahedralize") return tetrahedralize();
      if (sub->get_name() == "formats") return formats();
      if (sub->get_name() == "harmonic") return harmonic();
      if (sub->get_name() == "maxwell") return maxwell();
      if (sub->get_name() == "transport") return transport();
    }
  } catch (const std::exception& e) {
    std::cerr << "dec: error: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
