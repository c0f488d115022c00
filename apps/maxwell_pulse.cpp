// `dec maxwell pulse` (docs/maxwell.md): the leapfrog E ↔ B in a perfectly
// conducting cavity (dec::solvers::MaxwellLeapfrog), at fractions of the
// certified bound Δt_max = 2/√λ_max(M⁻¹S). From an initial pulse
// (B = curl of a Gaussian vector potential, E = 0) it records a probe
// signal and the energies, then checks:
//  - the staggered energy is conserved (relative drift), while the naive
//    one at mixed time levels oscillates;
//  - the probe's spectral peaks (FFT) sit at the cavity's discrete
//    frequencies ω_h (the eigenproblem on the same mesh) corrected for the
//    leapfrog's dispersion, (2/Δt) asin(ω_h Δt/2), within the frequency
//    resolution 2π/(N Δt);
//  - a run above the bound is refused unless forced, and a forced one is
//    stopped when its energy grows.

#include "maxwell.hpp"
#include "petsc_backend.hpp"
#include "report.hpp"

#include <dec/error.hpp>
#include <dec/geometry.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <iomanip>
#include <limits>
#include <iostream>
#include <random>
#include <sstream>
#include <thread>

namespace dec::cli::maxwell {
namespace {

using harmonic::Row;

// B = C a with a the edge integrals of A(x) = d exp(−|x − x0|²/w²), x0 off
// every symmetry plane of the box, so every mode is excited.
Eigen::VectorXd initial_potential(const SimplicialComplex& K, const solvers::MaxwellSystem& system) {
  const int N = K.ambient_dimension();
  const Eigen::RowVectorXd lo = K.positions().colwise().minCoeff();
  const Eigen::RowVectorXd extent = K.positions().colwise().maxCoeff() - lo;
  const double centre[] = {0.31, 0.42, 0.37}, direction[] = {1.0, 0.7, 0.4};
  Eigen::RowVectorXd x0(N), d(N);
  for (int c = 0; c < N; ++c) x0[c] = lo[c] + centre[c % 3] * extent[c], d[c] = direction[c % 3];
  const double w = 0.2 * extent.maxCoeff();
  const IndexMatrixView edges = K.simplices(1);
  Eigen::VectorXd a(system.unknowns.size());
  for (Eigen::Index j = 0; j < a.size(); ++j) {
    const Index e = system.unknowns[j];
    const Eigen::RowVectorXd p = K.positions().row(edges(e, 0)), q = K.positions().row(edges(e, 1));
    const Eigen::RowVectorXd mid = 0.5 * (p + q);
    a[j] = std::exp(-(mid - x0).squaredNorm() / (w * w)) * d.dot(q - p);
  }
  return a;
}

// The current source's edge: the unknown edge whose midpoint is nearest
// the pulse's centre (off every symmetry plane).
Eigen::VectorXd current_source(const SimplicialComplex& K, const solvers::MaxwellSystem& system) {
  const int N = K.ambient_dimension();
  const Eigen::RowVectorXd lo = K.positions().colwise().minCoeff();
  const Eigen::RowVectorXd extent = K.positions().colwise().maxCoeff() - lo;
  const double centre[] = {0.31, 0.42, 0.37};
  Eigen::RowVectorXd x0(N);
  for (int c = 0; c < N; ++c) x0[c] = lo[c] + centre[c % 3] * extent[c];
  const IndexMatrixView edges = K.simplices(1);
  Eigen::Index best = 0;
  double nearest = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < system.unknowns.size(); ++j) {
    const Index e = system.unknowns[j];
    const double d = (0.5 * (K.positions().row(edges(e, 0)) + K.positions().row(edges(e, 1))) - x0).squaredNorm();
    if (d < nearest) nearest = d, best = j;
  }
  Eigen::VectorXd j = Eigen::VectorXd::Zero(system.unknowns.size());
  j[best] = 1;
  return j;
}

// The certified stability bound of one level: the JSON "stability" entry
// and its text line.
struct StabilityReport {
  int level = 0;
  std::string mesh;
  solvers::StabilityBound bound;
  std::string dt_max_set_by, inner_product;
  std::string order_in_dt;  // why the order in Δt was not checked, or empty

  nlohmann::json to_json() const {
    nlohmann::json j{{"level", level},
            {"mesh", mesh},
            {"ritz_value", bound.ritz_value},
            {"residual", bound.residual},
            {"lambda_max_upper_bound", bound.upper_bound},
            {"gershgorin", bound.gershgorin},
            {"certificate", bound.certificate},
            {"dt_max", bound.dt_max()},
            {"dt_max_set_by", dt_max_set_by},
            {"dt_max_set_by_share", bound.dominant_share},
            {"inner_product", inner_product}};
    if (!order_in_dt.empty()) j["order_in_dt"] = order_in_dt;
    return j;
  }
  std::string str() const {
    std::ostringstream out;
    out << "level " << level << ": lambda_max <= " << bound.upper_bound << " (Ritz " << bound.ritz_value
        << " + residual " << bound.residual << ", certified by " << bound.certificate << "), dt_max = " << bound.dt_max()
        << ", set by the fastest mode's largest share (" << bound.dominant_share << ") on " << dt_max_set_by;
    return out.str();
  }
};

}  // namespace

int run_pulse(const Options& o) {
  const harmonic::Options& b = o.base;
  const bool from_file = !b.input.path.empty();
  std::optional<Mesh> file_mesh;
  if (from_file) file_mesh = load_mesh(b.input, b.json);
  const int levels = 1 + (b.refine >= 0 ? b.refine : 0);
  const std::vector<double> fractions = o.dt_fractions.empty() ? std::vector<double>{0.9} : o.dt_fractions;
  for (double f : fractions)
    if (!(f > 0) || !std::isfinite(f)) {
      std::ostringstream message;
      message << "--dt-fraction " << f << ": the time step must be a positive fraction of the stability bound";
      throw InputError(message.str());
    }
  for (std::size_t i = 0; i < fractions.size(); ++i)
    if (std::find(fractions.begin(), fractions.begin() + static_cast<std::ptrdiff_t>(i), fractions[i]) !=
        fractions.begin() + static_cast<std::ptrdiff_t>(i)) {
      std::ostringstream message;
      message << "--dt-fraction: " << fractions[i] << " is given twice (each fraction is one run of the order in dt)";
      throw InputError(message.str());
    }
  const double largest_fraction = *std::max_element(fractions.begin(), fractions.end());
  if (o.steps < 64) throw InputError("--steps " + std::to_string(o.steps) + ": at least 64 steps are needed for a spectrum");

  // The runs are time steps, not solvers: the level × step loop is the
  // pulse's own (a run that grows stops the study); the sequence and the
  // shared result are the framework's.
  study::Study study;
  study.command = "maxwell";
  study.problem = "pulse";
  if (file_mesh) study.input = describe_input(b.input, *file_mesh);
  const study::MeshSequence sequence = mesh_sequence(o, std::move(file_mesh), 0, resources::Work::time_steps);
  std::vector<Row>& rows = study.rows;
  std::vector<Check>& checks = study.checks;
  // More threads than the machine runs at once only wait on each other
  // (256 on 2 cores took over 60 s for a 0.3 s run): at most one per
  // hardware thread, said once.
  const unsigned hardware = std::thread::hardware_concurrency();
  const int threads = hardware > 0 ? std::min<int>(o.threads, static_cast<int>(hardware)) : o.threads;
  if (threads < o.threads) {
    study.warnings.push_back("--threads " + std::to_string(o.threads) + ": this machine runs " +
                             std::to_string(hardware) + " threads at once; using " + std::to_string(threads));
    if (!b.json) std::cerr << "dec: warning: " << study.warnings.back() << "\n";
  }
  nlohmann::json runs = nlohmann::json::array();
  std::vector<StabilityReport> bounds;
  Progress progress("pulse", levels * static_cast<int>(fractions.size()), show_progress(b));
  std::string reference_name;
  bool stopped = false;
  for (int level = 0; level < levels && !stopped; ++level) {
    const auto start = std::chrono::steady_clock::now();
    const Mesh mesh = sequence.level(level);
    const SimplicialComplex K = mesh.complex();
    const Geometry G(K);
    study.levels.push_back(study::describe_level(level, mesh, K));
    const solvers::MaxwellSystem system = cavity_system(
        o, mesh, G, ": M⁻¹S can then have negative eigenvalues (imaginary frequencies) and the leapfrog then grows "
                    "at any time step");
    const solvers::StabilityBound bound = [&] {
      try {
        // The certificate's inertia by MUMPS where it pays (petsc_backend::
        // mumps_pays), else CHOLMOD's simplicial LDLᵀ.
        const Index unknowns = system.unknowns.size();
        return solvers::stability_bound(system, solvers::default_inertia_max_unknowns,
                                        petsc_backend::mumps_pays(unknowns) ? petsc_backend::mumps_inertia("") : nullptr);
      } catch (const std::exception& e) {  // InputError or SolverError: name the mesh
        throw InputError(mesh.source + ": the stability bound: " + e.what());
      }
    }();
    StabilityReport report;
    report.level = level;
    report.mesh = mesh.source;
    report.bound = bound;
    report.dt_max_set_by = bound.dominant_edge >= 0 ? K.describe(1, bound.dominant_edge) : std::string();
    report.inner_product = dec::to_string(system.star);
    bounds.push_back(report);
    // The discrete frequencies the leapfrog should show, from the
    // eigenproblem on the same mesh.
    const int count = default_modes(o, K.dimension());
    check_mode_count(count, mesh, system);
    solvers::CavityOptions cavity_options;
    const solvers::CavityModes modes = [&] {
      try {
        return solvers::cavity_modes(system, count, cavity_options);
      } catch (const std::exception& e) {
        throw InputError(mesh.source + ": the cavity's modes: " + e.what());
      }
    }();
    const std::vector<ExactMode> reference = reference_modes(o, K, static_cast<std::size_t>(count), reference_name);
    const double build = seconds_since(start);
    const Eigen::VectorXd a = initial_potential(K, system);
    // A generic probe: a fixed random linear functional of e.
    std::mt19937 generator(b.seed);
    std::uniform_real_distribution<double> uniform(-1, 1);
    Eigen::VectorXd probe(system.unknowns.size());
    for (Eigen::Index i = 0; i < probe.size(); ++i) probe[i] = uniform(generator);
    const Eigen::VectorXd source = current_source(K, system);

    std::vector<double> steps_used, time_errors;  // for the order in Δt
    double smallest_shift = std::numeric_limits<double>::infinity(), largest_mismatch = 0;
    for (double fraction : fractions) {
      const double dt = fraction * bound.dt_max();
      progress.step(mesh.source + ", dt = " + std::to_string(fraction) + " dt_max");
      if (fraction >= 1 && !o.force) {
        std::ostringstream message;
        message << "--dt-fraction " << fraction << ": dt = " << dt << " is above the certified stability bound dt_max = "
                << bound.dt_max() << " (lambda_max <= " << bound.upper_bound << ", certified by " << bound.certificate
                << "), so the leapfrog would grow; pass --force to run it anyway";
        throw InputError(message.str());
      }
      if (fraction >= 1)
        std::cerr << "dec maxwell pulse: warning: dt = " << fraction << " dt_max is above the stability bound (--force)\n";
      Row row;
      row.problem = "pulse";
      row.mesh = mesh.source;
      // One curve over the time steps in the plot: the same name for every Δt.
      row.solver = system.diagonal_mass() ? "leapfrog" : "leapfrog-galerkin";
      row.level = level;
      row.h = harmonic::longest_edge(K);
      row.vertices = K.num_vertices();
      row.dofs = system.unknowns.size();
      row.build_s = build;
      row.factor_s = bound.seconds;

      const auto run_start = std::chrono::steady_clock::now();
      solvers::MaxwellLeapfrog leapfrog(system, dt);
      leapfrog.set_threads(threads);
      const bool current = o.excitation == "current";
      if (!current) leapfrog.set_state(Eigen::VectorXd::Zero(system.unknowns.size()), system.curl * a);
      std::vector<double> signal;
      // Every Δt runs for the same simulated time, --steps steps of the
      // largest: the same frequency resolution, and a smaller step costs more.
      const long long steps = std::max<long long>(
          64, std::llround(static_cast<double>(o.steps) * largest_fraction / fraction));
      signal.reserve(static_cast<std::size_t>(steps));
      // The current source: a Gaussian pulse J(t) = exp(−((t − 4τ)/τ)²) on
      // one edge, τ = 3/ω of the highest mode asked for (its spectrum is
      // still e^{−9/4} there), off after 8τ; the energy is conserved from then on.
      const double tau = 3 / std::sqrt(modes.omega2.maxCoeff()), source_off = current ? 8 * tau : 0;
      if (static_cast<double>(steps) * dt <= source_off) {
        std::ostringstream message;
        message << "--steps " << o.steps << ": the run (" << steps << " steps of " << dt
                << ") ends before the current source does (after 8 tau = " << source_off << "); run longer";
        throw InputError(message.str());
      }
      // The groups of modes the probe spectrum can tell apart (closer than
      // 2.5 resolutions merge). With all of several modes in one group the
      // frequency check could not fail: refuse such a run before stepping.
      const auto group_count = [&](double resolution) {
        int groups = 0;
        for (Index i = 0; i < count;) {
          Index j = i + 1;
          while (j < count && leapfrog_frequency(std::sqrt(modes.omega2[j]), dt) -
                                      leapfrog_frequency(std::sqrt(modes.omega2[j - 1]), dt) <
                                  2.5 * resolution)
            ++j;
          ++groups;
          i = j;
        }
        return groups;
      };
      const double planned_resolution = 2 * 3.14159265358979323846 / (static_cast<double>(steps) * dt);
      if (count > 1 && group_count(planned_resolution) < 2) {
        std::ostringstream message;
        message << "--steps " << o.steps << ": the probe's resolution " << planned_resolution << " after " << steps
                << " steps of " << dt << " merges all " << count
                << " modes into one group, so the frequency check could not fail; run longer (more --steps) or ask "
                   "fewer --modes";
        throw InputError(message.str());
      }
      auto advance = [&](bool with_energy) {
        const double staggered = with_energy ? leapfrog.step_with_energy() : (leapfrog.step(1), 0.0);
        const double t = (static_cast<double>(leapfrog.steps_taken()) - 0.5) * dt;
        if (t < source_off) leapfrog.inject_current(std::exp(-std::pow((t - 4 * tau) / tau, 2)) * source);
        signal.push_back(probe.dot(leapfrog.e()));
        return staggered;
      };
      double reference_naive = current ? 0 : leapfrog.naive_energy();
      double staggered0 = 0, drift = 0, naive_lo = std::numeric_limits<double>::infinity(), naive_hi = 0;
      bool conserving = false;  // past the source
      long long taken = 0;
      std::string failure;
      constexpr int check_every = 20;  // energy checks: a growing run stops early
      while (taken < steps) {
        const long long chunk = std::min<long long>(check_every, steps - taken);
        for (long long s = 0; s + 1 < chunk; ++s) advance(false);
        const double staggered = advance(true);
        taken += chunk;
        progress.fraction(static_cast<double>(taken) / static_cast<double>(steps));
        const double naive = leapfrog.naive_energy();
        if (!std::isfinite(naive) || (reference_naive > 0 && naive > 1e6 * reference_naive)) {
          std::ostringstream message;
          message << "the energy grew by a factor " << naive / reference_naive << " in " << taken << " steps at dt = "
                  << fraction << " dt_max (dt_max = " << bound.dt_max() << ", certified by " << bound.certificate << ")";
          // Below a certified bound the leapfrog of a positive definite
          // system cannot grow: then the cause is the operator, not Δt.
          if (fraction <= 1)
            message << ": below the certified bound, so the cause is not the time step but an operator that is not "
                       "positive definite (a negative star entry; --star automatic or galerkin avoids them)";
          else
            message << ": above the stability bound (--force), the time step is the cause";
          message << "; stopped";
          failure = message.str();
          break;
        }
        if (!conserving && taken * dt > source_off) {
          conserving = true;
          staggered0 = staggered;
          if (current) reference_naive = naive;
        }
        if (conserving) {
          drift = std::max(drift, std::abs(staggered - staggered0) / staggered0);
          naive_lo = std::min(naive_lo, naive), naive_hi = std::max(naive_hi, naive);
        }
      }
      row.solve_s = seconds_since(run_start);
      row.total_s = row.build_s + row.factor_s + row.solve_s;
      row.iterations = static_cast<int>(std::min<long long>(taken, std::numeric_limits<int>::max()));
      nlohmann::json run{{"level", level},         {"mesh", mesh.source},      {"dt_fraction", fraction},
                         {"dt", dt},               {"steps", taken},           {"excitation", o.excitation},           {"seconds", row.solve_s},
                         {"steps_per_second", taken / std::max(row.solve_s, 1e-12)}};
      if (!failure.empty()) {
        row.status = "unstable";
        row.note = failure;
        run["status"] = "unstable";
        run["message"] = failure;
        rows.push_back(row);
        runs.push_back(run);
        std::ostringstream name;
        name << "level " << level << ", dt = " << fraction << " dt_max: the run stays bounded";
        checks.push_back({name.str(), false, failure});  // the error line names it (Study::exit_status)
        stopped = true;
        break;
      }
      run["status"] = "ok";
      run["staggered_energy_drift"] = drift;
      run["naive_energy_oscillation"] = (naive_hi - naive_lo) / staggered0;
      std::ostringstream name;
      name << "level " << level << ", dt = " << fraction << " dt_max";
      std::ostringstream energy;
      energy << "relative drift " << drift << "; the naive energy at mixed time levels varies by "
             << (naive_hi - naive_lo) / staggered0;
      checks.push_back({name.str() + ": staggered energy conserved over " + std::to_string(taken) +
                            " steps (relative drift <= 1e-10)",
                        drift <= 1e-10, energy.str()});

      // Frequencies: the discrete ω_h, dispersion-corrected, in groups of
      // those closer than 2.5 resolutions (a Hann-windowed FFT does not
      // separate them), each against the nearest peak of the probe
      // spectrum: it must lie within the group's range widened by the
      // resolution. Single-mode groups also give the time stepping's error.
      const double top = std::sqrt(modes.omega2.maxCoeff());
      const ProbeSpectrum spectrum =
          probe_spectrum(signal, dt, 1e-4, std::min(1.5 * top, 0.999 * 2 / dt));
      nlohmann::json matched = nlohmann::json::array();
      int found = 0, groups = 0;
      double worst_mismatch = 0, worst_exact = 0, worst_time = 0;
      for (Index i = 0; i < count;) {
        Index j = i + 1;
        while (j < count && leapfrog_frequency(std::sqrt(modes.omega2[j]), dt) -
                                    leapfrog_frequency(std::sqrt(modes.omega2[j - 1]), dt) <
                                2.5 * spectrum.resolution)
          ++j;
        ++groups;
        const double low = leapfrog_frequency(std::sqrt(modes.omega2[i]), dt);
        const double high = leapfrog_frequency(std::sqrt(modes.omega2[j - 1]), dt);
        const double omega_h = std::sqrt(0.5 * (modes.omega2[i] + modes.omega2[j - 1]));
        const double predicted = 0.5 * (low + high);
        const std::optional<SpectralPeak> peak = nearest_peak(spectrum, predicted);
        nlohmann::json m{{"modes", j - i}, {"omega_h", omega_h}, {"leapfrog_predicted", predicted},
                         {"leapfrog_predicted_range", {low, high}}};
        if (peak) {
          const double mismatch = std::max({0.0, low - peak->omega, peak->omega - high});
          m["peak"] = peak->omega;
          m["mismatch"] = mismatch;
          if (mismatch <= spectrum.resolution) ++found;
          worst_mismatch = std::max(worst_mismatch, mismatch);
          if (high - low <= 1e-6 * low) {  // one frequency (a single mode or an exact multiplet)
            worst_time = std::max(worst_time, std::abs(peak->omega - omega_h) / omega_h);
            largest_mismatch = std::max(largest_mismatch, mismatch / omega_h);
            smallest_shift = std::min(smallest_shift, (predicted - omega_h) / omega_h);
          }
          if (!reference.empty()) {
            const double exact = std::sqrt(reference[static_cast<std::size_t>(i)].omega2);
            m["exact"] = exact;
            worst_exact = std::max(worst_exact, std::abs(peak->omega - exact) / exact);
          }
        }
        matched.push_back(m);
        i = j;
      }
      run["resolution"] = spectrum.resolution;
      run["frequencies"] = matched;
      run["max_mismatch"] = worst_mismatch;
      std::ostringstream d;
      d << found << " of " << groups << " groups of modes (closer than 2.5 resolutions) within the resolution " << spectrum.resolution << " (largest mismatch "
        << worst_mismatch << ")";
      checks.push_back({name.str() + ": probe peaks at the dispersion-corrected cavity frequencies", found == groups,
                        d.str()});
      // relative_l2: the time stepping's own error, the peaks against the
      // mesh's ω_h (dispersion, O(Δt²)); relative_max: against the exact
      // cavity, the mesh's error included.
      row.error_l2 = row.relative_l2 = worst_time;
      steps_used.push_back(dt);
      time_errors.push_back(worst_time);
      run["max_relative_error_vs_omega_h"] = worst_time;
      if (!reference.empty()) {
        row.error_max = row.relative_max = worst_exact;
        run["max_relative_error_vs_exact"] = worst_exact;
      }
      std::ostringstream note;
      note << "dt = " << fraction << " dt_max, energy drift " << drift;
      row.note = note.str();
      rows.push_back(row);
      runs.push_back(run);
      if (!o.probe_csv.empty() && level == levels - 1 && fraction == fractions.back()) {
        CsvTable table({"step", "time", "probe"});
        for (std::size_t s = 0; s < signal.size(); ++s)
          table.add_row({std::to_string(s + 1), csv_number((s + 1) * dt), csv_number(signal[s])});
        write_text_file(o.probe_csv, table.str());
      }
      if (level == levels - 1 && fraction == fractions.back()) {
        std::ostringstream title;
        title << "|E| after " << taken << " leapfrog steps (" << mesh.source << ")";
        study.output = write_mode_pictures(o, mesh, K, system, leapfrog.e(), {""}, title.str());
      }
    }
    // The leapfrog's dispersion (2/Δt) asin(ωΔt/2) − ω ≈ ω³Δt²/24: second order in Δt.
    // Only where the dispersion is well above how well the peaks are
    // located (at low frequencies, ω³Δt²/24 drowns in the peak error).
    if (!stopped && steps_used.size() >= 2 && !(smallest_shift >= 10 * largest_mismatch)) {
      std::ostringstream d;
      d << "not checked: the smallest predicted dispersion shift " << smallest_shift
        << " (relative) is below 10 times the largest peak mismatch " << largest_mismatch;
      bounds.back().order_in_dt = d.str();
    } else if (!stopped && steps_used.size() >= 2) {
      // fitted_order fits the last three points: the smallest steps last.
      std::vector<std::size_t> order_of(steps_used.size());
      std::iota(order_of.begin(), order_of.end(), 0);
      std::sort(order_of.begin(), order_of.end(), [&](std::size_t a, std::size_t c) { return steps_used[a] > steps_used[c]; });
      std::vector<double> h, e;
      for (std::size_t i : order_of)
        if (time_errors[i] > 0) h.push_back(steps_used[i]), e.push_back(time_errors[i]);
      const auto order = harmonic::fitted_order(h, e);
      std::ostringstream d;
      if (order) d << "fitted over the " << std::min<std::size_t>(3, h.size()) << " smallest steps: " << *order;
      else d << "not enough steps with a measurable error";
      checks.push_back({"level " + std::to_string(level) + ": the frequency error from time stepping is second order in "
                        "dt (1.8 to 2.2)", order && *order >= 1.8 && *order <= 2.2, d.str()});
    }
  }
  progress.done();
  harmonic::write_outputs(b, "pulse", rows, "max relative frequency error from time stepping", "maxwell");
  if (b.json) {
    nlohmann::json doc = study.to_json();
    nlohmann::json stability = nlohmann::json::array();
    for (const StabilityReport& s : bounds) stability.push_back(s.to_json());
    doc["star"] = dec::to_string(b.star);
    doc["material"] = o.material;
    doc["stability"] = stability;
    doc["leapfrog"] = runs;
    doc["reference"] = reference_name.empty() ? nlohmann::json() : nlohmann::json(reference_name);
    print_json(doc);
  } else {
    std::cout << "dec maxwell pulse: leapfrog b -= dt C e, e += dt M^-1 C^T star2 b; star " << dec::to_string(b.star) << "\n";
    for (const StabilityReport& s : bounds) std::cout << "  " << s.str() << "\n";
    study.print_runs(std::cout, "dt_err");
    study.print_checks(std::cout);
  }
  return study.exit_status();
}

}  // namespace dec::cli::maxwell
