// `dec transport` (transport.hpp, docs/transport.md): registration of the
// subcommand and its options. Needs the core library only.

#include "commands.hpp"
#include "option_checks.hpp"
#include "output_paths.hpp"
#include "transport.hpp"

#include <map>
#include <memory>

namespace dec::cli {

Run add_transport(CLI::App& app) {
  auto* cmd = app.add_subcommand("transport",
                                 "Advection by a divergence-free field with the Lie derivative: a scalar "
                                 "and a density, error against run time (docs/transport.md)");
  auto o = std::make_shared<transport::Options>();
  add_mesh_input(cmd, o->input,
                 "Mesh file: a triangle surface in R^3 or a flat mesh in "
                 "R^2/R^3 (default: the "
                 "built-in --domain)",
                 false);
  cmd->add_option("--domain", o->domain,
                  "Built-in mesh: sphere (icosphere, solid-body rotation), "
                  "irregular-sphere "
                  "(needle triangles), square or cube (--flow)")
      ->check(CLI::IsMember({"sphere", "irregular-sphere", "square", "cube"}));
  cmd->add_option("--refine", o->refine,
                  "Refinement levels after the first mesh (default: 2 "
                  "built-in, 0 for a file)")
      ->check(CLI::Range(0, 6));
  cmd->add_option("--n", o->n,
                  "Built-in mesh: subdivisions of the first sphere (default 2) "
                  "or cells per side (square "
                  "16, cube 4)")
      ->check(CLI::Range(1, 256));
  cmd->add_flag("--force", o->force,
                "Run even when the memory estimate of the finest level exceeds what the machine has available "
                "(docs/harmonic.md, \"Resource limits\")");
  cmd->add_option("--flow", o->flow,
                  "Flat meshes: rotation (one turn about the centre, a compact "
                  "bump; default) or "
                  "swirl (LeVeque's deformation, tangent to the bounding box, "
                  "forward and back)")
      ->check(CLI::IsMember({"rotation", "swirl"}));
  cmd->add_option("--form", o->form,
                  "scalar (a 0-form, carried along), density (an n-form, its "
                  "mass conserved) or both")
      ->check(CLI::IsMember({"scalar", "density", "both"}));
  cmd->add_option("--contraction", o->contraction.rule,
                  "extrusion (Whitney forms and the linear field, default) or "
                  "algebraic (Lemma 10.2 per simplex)")
      ->transform(
          CLI::CheckedTransformer(std::map<std::string, ContractionRule>{{"extrusion", ContractionRule::extrusion},
                                                                         {"algebraic", ContractionRule::algebraic}},
                                  CLI::ignore_case));
  cmd->add_option("--shares", o->contraction.shares,
                  "Weights of the simplices around a face: barycentric "
                  "(default, convex on every mesh) or "
                  "circumcentric (the Hodge star's own)")
      ->transform(
          CLI::CheckedTransformer(std::map<std::string, DualShares>{{"barycentric", DualShares::barycentric},
                                                                    {"circumcentric", DualShares::circumcentric}},
                                  CLI::ignore_case));
  cmd->add_option("--scheme", o->scheme,
                  "central (faces average their simplices: accurate, but grows "
                  "on obtuse "
                  "meshes), upwind (each face from the simplex the flow comes "
                  "from: dissipative) "
                  "or automatic (default: central on acute and non-obtuse "
                  "meshes, else upwind)")
      ->check(CLI::IsMember({"central", "upwind", "automatic"}));
  cmd->add_option("--dt-fraction", o->dt_fractions,
                  "Time steps as fractions of the estimated RK4 stability limit "
                  "2 sqrt(2) / rho(L_X), comma separated (default 0.5)")
      ->delimiter(',');
  cmd->add_option("--time", o->time,
                  "Final time (default: one turn on a sphere, 1 in a box, the "
                  "diameter on a surface)")
      ->check(positive_number);
  cmd->add_option("--jitter", o->jitter,
                  "Move interior vertices randomly by up to this fraction of "
                  "their shortest edge")
      ->check(CLI::Range(0.0, 0.45));
  cmd->add_option("--seed", o->seed, "Seed of --jitter and of the stability estimate");
  cmd->add_option("--stretch", o->stretch, "Per-axis factors applied to every level (needles), comma separated")
      ->delimiter(',');
  cmd->add_option("--scale", o->scale, "Positions multiplied by this")->check(positive_number);
  add_output_file(cmd, "--csv", o->csv, "Write one CSV row per run to this file");
  add_output_file(cmd, "--plot", o->plot, "Write the work-precision diagram (error against run time) as SVG");
  add_output_file(cmd, "-o,--output", o->output,
                  "Write the finest level's final and initial fields as OUT.scalar.vtu / "
                  "OUT.density.vtu (OUT.vtu names the set)");
  cmd->add_flag("--ascii", o->ascii, "-o as text with 17 digits (default: raw appended binary)");
  cmd->add_flag("--json", o->json, "Print one JSON document (docs/cli-json.md)");
  cmd->add_flag("--quiet", o->quiet, "No progress lines on stderr");
  cmd->add_flag("--progress", o->progress, "Progress lines on stderr also with --json");
  return [o] { return transport::run(*o); };
}

}  // namespace dec::cli
