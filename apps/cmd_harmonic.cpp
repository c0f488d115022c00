// `dec harmonic <poisson|laplace|spectrum|hodge>` (docs/harmonic.md):
// registration of the subcommands and their options. Built without the
// SuiteSparse component, the subcommand exists and says so.

#include "commands.hpp"
#include "output_paths.hpp"
#include "mesh_input.hpp"

#include <dec/error.hpp>
#include <dec/version.hpp>
#if DEC_WITH_SUITESPARSE
#include "harmonic.hpp"
#endif

#include <memory>

namespace dec::cli {

#if DEC_WITH_SUITESPARSE

Run add_harmonic(CLI::App& app) {
  auto* cmd = app.add_subcommand("harmonic", "Harmonic demos with the sparse solvers, error against run time "
                                             "(docs/harmonic.md)");
  cmd->require_subcommand(1);
  auto o = std::make_shared<harmonic::Options>();
  struct Problem {
    const char* name;
    const char* help;
  };
  const Problem problems[] = {
      {"poisson", "-lap u = f with Dirichlet data: manufactured solution, errors and observed order"},
      {"laplace", "A harmonic function with Dirichlet data on boundary parts (labels or coordinate rules)"},
      {"spectrum", "Smallest Laplace-Beltrami eigenvalues of a surface (default: icosphere, against l(l+1))"},
      {"hodge", "Hodge decomposition of a 1-form and the harmonic forms of every degree"},
  };
  for (const Problem& p : problems) {
    auto* sub = cmd->add_subcommand(p.name, p.help);
    add_mesh_input(sub, o->input, "Mesh file (default: the problem's built-in mesh)", false);
    sub->add_option("--refine", o->refine, "Refinement levels after the first mesh (default: 3 for the built-in "
                                           "poisson/spectrum/hodge meshes, else 0)")
        ->check(CLI::Range(0, 8));
    sub->add_option("--n", o->n, "Built-in mesh size of the first level (box: cubes per side, icosphere: "
                                 "subdivisions, torus: cells around)")
        ->check(CLI::Range(1, 400));
    sub->add_option("--split", o->split, "Built-in box: kuhn or ex42")->check(CLI::IsMember({"kuhn", "ex42"}));
    sub->add_option("--solver", o->solvers,
                    "Solvers, comma separated: automatic, cholmod, umfpack, cg, cg-ic, ldlt, spqr, or all "
                    "(one curve each in the plot); poisson and laplace also petsc-amg, petsc-jacobi (PETSc's CG "
                    "with BoomerAMG or Jacobi), spectrum also slepc (SLEPc's Krylov-Schur with MUMPS), under mpirun "
                    "-n P; docs/petsc.md")
        ->delimiter(',');
    if (std::string(p.name) != "hodge")
      sub->add_option("--backend", o->backend,
                      "suitesparse (default: the serial solvers) or petsc: the PETSc solver of the demo (poisson, "
                      "laplace: petsc-amg; spectrum: slepc, SLEPc's Krylov-Schur), under mpirun -n P; docs/petsc.md")
          ->check(CLI::IsMember({"suitesparse", "petsc"}));
    harmonic::add_star_option(sub, o->star,
                    {InnerProduct::automatic, InnerProduct::diagonal, InnerProduct::intrinsic, InnerProduct::galerkin},
                    "Inner product: automatic (default: the first positive of diagonal, intrinsic, galerkin), "
                    "diagonal (circumcentric stars), intrinsic (the intrinsic Delaunay triangulation of a surface), "
                    "galerkin (Whitney mass matrices); docs/inner-products.md");
    add_output_file(sub, "-o,--output", o->output,
                    "Write the finest level's fields on the mesh: .vtu (every degree, 1-forms also as cell "
                    "vectors), .ply or .obj (vertex values; ply also face values)");
    sub->add_flag("--ascii", o->ascii, "-o OUT.vtu as text with 17 digits (default: raw appended binary)");
    if (std::string(p.name) == "poisson" || std::string(p.name) == "laplace" || std::string(p.name) == "spectrum")
      add_output_file(sub, "--render", o->render,
                      "Draw the finest level's field on a triangle surface as SVG (poisson, laplace: u; spectrum: "
                      "the first mode above the constants)");
    add_output_file(sub, "--csv", o->csv, "Write one CSV row per run to this file");
    add_output_file(sub, "--plot", o->plot, "Write the work-precision diagram (error against run time) as SVG");
    add_output_file(sub, "--residual-plot", o->residual_plot,
                    "Write the relative residual against the iteration as SVG, one curve per run (a direct solve: "
                    "one point)");
    sub->add_flag("--json", o->json, "Print one JSON document (docs/cli-json.md)");
    sub->add_flag("--quiet", o->quiet, "No progress lines on stderr");
    sub->add_flag("--force", o->force, "Run even when the memory estimate of the finest level exceeds what the "
                                       "machine has available (docs/harmonic.md, \"Resource limits\")");
    sub->add_flag("--progress", o->progress, "Progress lines on stderr also with --json");
    sub->add_option("--jitter", o->jitter, "Move interior vertices randomly by up to this fraction of their "
                                           "shortest edge")
        ->check(CLI::Range(0.0, 0.45));
    sub->add_option("--seed", o->seed, "Seed of --jitter");
    sub->add_option("--scale", o->scale, "Multiply every position by this factor");
    sub->add_option("--translate", o->translate, "Add this to every coordinate (after --scale)");
    sub->add_option("--stretch", o->stretch, "Per-axis factors, comma separated (needle-shaped elements)")
        ->delimiter(',');
    const std::string name = p.name;
    if (name == "poisson") {
      sub->add_option("--source", o->source, "f: manufactured, zero, one, or a file of one value per vertex");
      sub->add_option("--boundary-data", o->boundary_data,
                      "g: manufactured, zero, one, or a file of one value per vertex (used on the boundary)");
    }
    if (name == "poisson" || name == "laplace") {
      sub->add_option("--coefficient", o->coefficient, "none, or layered: k = 1 below the middle of the last axis, "
                                                       "--contrast above")
          ->check(CLI::IsMember({"none", "layered"}));
      sub->add_option("--contrast", o->contrast, "Ratio of the layered coefficient");
    }
    if (name == "laplace")
      sub->add_option("--dirichlet", o->dirichlet,
                      "PART=VALUE, repeatable: PART is xmin..zmax, boundary, label:N, name:NAME, loop:N (a "
                      "boundary loop as dec info lists them), component:N (the boundary of a connected component) "
                      "or where:EXPR (boundary vertices with e.g. x<0.1&z>=2.5); the last part listed wins where "
                      "parts meet");
    if (name == "spectrum")
      sub->add_option("--boundary", o->boundary,
                      "natural (default: zero normal derivative, the Neumann spectrum) or dirichlet (u = 0 on the "
                      "boundary vertices)")
          ->check(CLI::IsMember({"natural", "dirichlet"}));
    if (name == "spectrum") sub->add_option("--modes", o->modes, "Eigenvalues to compute, the b0 zero ones (one per component) "
                                                                   "included (default 16, or b0 + 15)")->check(CLI::Range(1, 400));
    if (name == "hodge") {
      sub->add_option("--degree", o->degree, "Degree of the decomposed form")->check(CLI::Range(0, 3));
      sub->add_option("--field", o->field,
                      "Decompose the form of this vector field instead of the sampled F: a file of N numbers per "
                      "vertex row of the mesh file");
      sub->add_option("--form", o->form,
                      "Decompose this k-form: a file of one value per k-simplex, in the order of dec export's "
                      "simplices<k>.txt");
      sub->add_option("--harmonic-method", o->harmonic_method,
                      "How the harmonic bases are found: projection (exact cocycle representatives made co-closed; "
                      "degrees 0, 1 and n), spectral (the kernel of a Laplacian by Lanczos), or automatic "
                      "(projection where it applies)")
          ->check(CLI::IsMember({"automatic", "projection", "spectral"}));
    }
  }
  return [cmd, o] {
    for (const auto* sub : cmd->get_subcommands()) {
      const std::string name = sub->get_name();
      if (name == "poisson") return harmonic::run_poisson(*o, false);
      if (name == "laplace") return harmonic::run_poisson(*o, true);
      if (name == "spectrum") return harmonic::run_spectrum(*o);
      if (name == "hodge") return harmonic::run_hodge(*o);
    }
    return 2;
  };
}

#else

Run add_harmonic(CLI::App& app) {
  auto* cmd = app.add_subcommand("harmonic", "Harmonic demos (needs the SuiteSparse component)");
  cmd->allow_extras();
  return []() -> int {
    throw InputError("harmonic: this dec was built without the SuiteSparse component (DEC_WITH_SUITESPARSE): "
                     "install libsuitesparse-dev, libopenblas-dev and libspectra-dev and reconfigure");
  };
}

#endif

}  // namespace dec::cli
