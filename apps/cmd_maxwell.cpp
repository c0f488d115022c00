// `dec maxwell <cavity|pulse>` (docs/maxwell.md): registration of the
// subcommands and their options. Built without the SuiteSparse component,
// the subcommand exists and says so.

#include "commands.hpp"
#include "output_paths.hpp"
#include "mesh_input.hpp"

#include <dec/error.hpp>
#include <dec/version.hpp>
#if DEC_WITH_SUITESPARSE
#include "maxwell.hpp"
#endif

#include <memory>

namespace dec::cli {

#if DEC_WITH_SUITESPARSE

Run add_maxwell(CLI::App& app) {
  auto* cmd = app.add_subcommand("maxwell", "Electromagnetics demos: cavity resonances and the time-domain leapfrog "
                                            "(docs/maxwell.md)");
  cmd->require_subcommand(1);
  auto o = std::make_shared<maxwell::Options>();
  o->base.refine = -1;
  struct Problem {
    const char* name;
    const char* help;
  };
  const Problem problems[] = {
      {"cavity", "Resonances of a perfectly conducting cavity (default: the unit cube) against the exact values"},
      {"pulse", "Leapfrog E/B at a fraction of the certified stability bound: energy and probe frequencies"},
  };
  for (const Problem& p : problems) {
    const std::string name = p.name;
    auto* sub = cmd->add_subcommand(p.name, p.help);
    harmonic::Options& b = o->base;
    add_mesh_input(sub, b.input, "Mesh file (default: the built-in unit cube or square)", false);
    sub->add_option("--refine", b.refine, name == "cavity" ? "Refinement levels after the first mesh (default: 2 for "
                                                             "the built-in mesh, else 0)"
                                                           : "Refinement levels after the first mesh (default 0)")
        ->check(CLI::Range(0, 6));
    sub->add_option("--n", b.n, "Built-in mesh: cells per side of the first level (default 4)")->check(CLI::Range(1, 200));
    sub->add_option("--domain", o->domain, "Built-in mesh: cube (unit cube) or square (unit square, E in the plane)")
        ->check(CLI::IsMember({"cube", "square"}));
    sub->add_option("--split", b.split, "Built-in cube: kuhn or ex42")->check(CLI::IsMember({"kuhn", "ex42"}));
    harmonic::add_star_option(sub, b.star, {InnerProduct::automatic, InnerProduct::diagonal, InnerProduct::galerkin},
                              "automatic (default: diagonal unless a star1 or star2 entry is negative, then galerkin), "
                              "diagonal (circumcentric, condensed) or galerkin (Whitney/Nedelec mass matrices)");
    sub->add_option("--modes", o->modes, "Resonances to compute (default 11 in 3D, 8 in 2D: complete multiplets)")
        ->check(CLI::Range(1, 400));
    sub->add_option("--material", o->material, "none, uniform, slab (eps below --slab-height of the last axis) or "
                                               "sphere (eps in the ball of radius 1/4 at the centre)")
        ->check(CLI::IsMember({"none", "uniform", "slab", "sphere"}));
    sub->add_option("--permittivity", o->permittivity, "eps of the material (default 1e4)");
    sub->add_option("--permeability", o->permeability, "mu everywhere (default 1)");
    sub->add_option("--slab-height", o->slab_height, "Slab: the fraction of the last axis filled (default 0.5)")
        ->check(CLI::Range(0.01, 0.99));
    sub->add_option("--jitter", b.jitter, "Move interior vertices randomly by up to this fraction of their shortest "
                                          "edge (meshes with negative star1 entries)")
        ->check(CLI::Range(0.0, 0.45));
    sub->add_option("--seed", b.seed, "Seed of --jitter and of the probe");
    add_output_file(sub, "--csv", b.csv, "Write one CSV row per run to this file");
    add_output_file(sub, "--plot", b.plot, "Write the work-precision diagram (error against run time) as SVG");
    add_output_file(sub, "-o,--output,--vtu", o->vtu,
                    "Write the finest mesh's fields as VTU (cavity: every mode, named modeK_omega2=W_...; pulse: the "
                    "final E): |E|, E_x, E_y, E_z per cell and E on the edges");
    sub->add_flag("--ascii", b.ascii, "--vtu as text with 17 digits (default: raw appended binary)");
    add_output_file(sub, "--slice", o->slice, "Write |E| of that field on a slice (3D: the middle of the last axis) as SVG");
    sub->add_flag("--json", b.json, "Print one JSON document (docs/cli-json.md)");
    sub->add_flag("--quiet", b.quiet, "No progress lines on stderr");
    if (name == "cavity")
      sub->add_flag("--force", b.force, "Run even when the memory estimate of the finest level exceeds what the "
                                        "machine has available (docs/harmonic.md, \"Resource limits\")");
    sub->add_flag("--progress", b.progress, "Progress lines on stderr also with --json");
    if (name == "cavity") {
      sub->add_option("--solver", b.solvers, "Factorisations of K - sigma M, comma separated: automatic, cholmod, "
                                             "umfpack, ldlt, or all (one curve each in the plot), or slepc (SLEPc's "
                                             "Krylov-Schur with MUMPS, under mpirun -n P; docs/petsc.md)")
          ->delimiter(',');
      sub->add_option("--backend", b.backend,
                      "suitesparse (default: Spectra's Lanczos on a SuiteSparse factorisation) or petsc (--solver "
                      "slepc and the MUMPS inertia count, under mpirun -n P; docs/petsc.md)")
          ->check(CLI::IsMember({"suitesparse", "petsc"}));
      sub->add_option("--inertia", o->inertia,
                      "The Sylvester inertia count of K - sigma M: mumps (MUMPS's LDL^T through PETSc, with pivoting; "
                      "the default where dec::petsc is built) or cholmod (CHOLMOD's simplicial LDL^T)")
          ->check(CLI::IsMember({"mumps", "cholmod"}));
      add_output_file(sub, "--residual-plot", b.residual_plot,
                      "Write each run's final eigenpair residual as SVG (one point per run: Lanczos keeps no "
                      "history)");
    } else {
      sub->add_option("--dt-fraction", o->dt_fractions, "Time steps as fractions of the certified bound dt_max, comma "
                                                        "separated (default 0.9; one curve point each)")
          ->delimiter(',');
      sub->add_option("--steps", o->steps, "Leapfrog steps at the largest --dt-fraction (default 100000); the other fractions run for the same simulated time")->check(CLI::Range(1LL, 100000000LL));
      sub->add_flag("--force", o->force,
                    "Run anyway where the run is otherwise refused before it starts: a time step at or above the "
                    "stability bound, a mesh beyond the memory estimate (docs/harmonic.md, \"Resource limits\"); a "
                    "run that then grows is stopped and fails (exit 1)");
      sub->add_option("--excitation", o->excitation, "pulse: initial B = curl of a Gaussian vector potential, E = 0; "
                                                     "current: a Gaussian current pulse on one edge, fields 0")
          ->check(CLI::IsMember({"pulse", "current"}));
      sub->add_option("--threads", o->threads, "Threads of the leapfrog step (diagonal star; bit-identical results; "
                                               "pays on large meshes only)")
          ->check(CLI::Range(1, 256));
      add_output_file(sub, "--probe-csv", o->probe_csv, "Write the probe signal (step, time, value) as CSV");
    }
  }
  return [cmd, o] {
    for (const auto* sub : cmd->get_subcommands()) {
      const std::string name = sub->get_name();
      if (name == "cavity") return maxwell::run_cavity(*o);
      if (name == "pulse") return maxwell::run_pulse(*o);
    }
    return 2;
  };
}

#else

Run add_maxwell(CLI::App& app) {
  auto* cmd = app.add_subcommand("maxwell", "Electromagnetics demos (needs the SuiteSparse component)");
  cmd->allow_extras();
  return []() -> int {
    throw InputError("maxwell: this dec was built without the SuiteSparse component (DEC_WITH_SUITESPARSE): "
                     "install libsuitesparse-dev, libopenblas-dev and libspectra-dev and reconfigure");
  };
}

#endif

}  // namespace dec::cli
