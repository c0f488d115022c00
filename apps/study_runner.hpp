#pragma once
// The runner of a study (study.hpp): levels × solvers, with the handling
// of a failed solve that every demo shares. Needs the solver component
// (solvers::SolverError).

#include "study.hpp"

#include <dec/error.hpp>
#include <dec/solvers/linear_solver.hpp>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace dec::cli::study {

/// For each level l of `sequence`:
/// 1. `prepare(l, mesh)` assembles what the solvers share and returns it as
///    a state whose member `row` is the row every run of the level starts
///    from (mesh, level, h, unknowns, build time, note). An exception here
///    (InputError) ends the study: the mesh does not fit the problem. Its
///    message is prefixed with the mesh's source ("k.obj: geometry: edge 3
///    [2 3] has zero volume") unless it names it already or is a FileError
///    (which names its own file).
/// 2. per solver name, `solve(state, name, row)` fills a copy of the row;
///    a solvers::SolverError marks that run failed, its message in the note
///    in front of what was there, and the other runs go on; an InputError
///    ends the study, with the mesh's source in front as in 1.
///    row.total_s = build + factor + solve.
/// 3. `finish(state, l)`: after the level's runs (outputs of the finest).
/// Progress shows one step per run.
template <class Prepare, class Solve, class Finish>
void run_levels(const MeshSequence& sequence, const std::vector<std::string>& solvers, Progress& progress,
                std::vector<Row>& rows, Prepare&& prepare, Solve&& solve, Finish&& finish) {
  for (int level = 0; level < sequence.levels(); ++level) {
    const Mesh mesh = sequence.level(level);
    auto state = [&] {
      try {
        return prepare(level, mesh);
      } catch (const FileError&) {  // names its own file (a value file, an output)
        throw;
      } catch (const InputError& e) {
        const std::string what = e.what();
        if (what.find(mesh.source) != std::string::npos) throw;
        throw InputError(mesh.source + ": " + what);
      }
    }();
    for (const std::string& name : solvers) {
      Row row = state.row;
      row.solver = name;
      progress.step(row.mesh + " (" + std::to_string(row.vertices) + " vertices), " + name);
      try {
        solve(state, name, row);
      } catch (const solvers::SolverError& e) {
        row.status = "failed";
        row.note = e.what() + (row.note.empty() ? std::string() : "; " + row.note);
      } catch (const FileError&) {
        throw;
      } catch (const InputError& e) {  // ends the study, as in prepare
        const std::string what = e.what();
        if (what.find(mesh.source) != std::string::npos) throw;
        throw InputError(mesh.source + ": " + what);
      }
      // A NaN or infinite error or residual (the scale of the mesh or the
      // data overflowed) is never "ok": the run's checks fail with it.
      if (row.status == "ok" && !(std::isfinite(row.error_l2) && std::isfinite(row.error_max) &&
                                  std::isfinite(row.relative_l2) && std::isfinite(row.relative_max) &&
                                  std::isfinite(row.residual))) {
        row.status = "not finite";
        row.note = "the error or the residual is not finite (nan or inf)" +
                   (row.note.empty() ? std::string() : "; " + row.note);
      }
      row.total_s = row.build_s + row.factor_s + row.solve_s;
      rows.push_back(std::move(row));
    }
    finish(state, level);
  }
}

}  // namespace dec::cli::study
