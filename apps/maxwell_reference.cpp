// Reference values and signal analysis for the cavity demo
// (maxwell_reference.hpp): closed-form and Yee-lattice cavity modes, the
// slab-loaded cavity by exact per-layer Sturm–Liouville solutions, and the
// peaks of a probe signal's spectrum.

#include "maxwell_reference.hpp"

#include <dec/error.hpp>

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>

namespace dec::cli::maxwell {
namespace {

constexpr double pi = 3.14159265358979323846;

// A number for a message, the same whatever the global locale is.
std::string number(double v) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << v;
  return out.str();
}

bool index_less(const ExactMode& x, const ExactMode& y) {
  return std::tie(x.index, x.family) < std::tie(y.index, y.family);
}

bool mode_less(const ExactMode& x, const ExactMode& y) {
  return std::tie(x.omega2, x.index, x.family) < std::tie(y.omega2, y.index, y.family);
}

void check_dimension(int dimension) {
  if (dimension != 2 && dimension != 3) {
    throw InputError("cavity dimension " + std::to_string(dimension) + " is not supported: it must be 2 or 3");
  }
}

// --- Empty cavity ----------------------------------------------------------

// Appends the modes of the empty cavity with value(m, n, p) ≤ bound and
// every index below `limit`, in the multiplicities of the header. `value`
// must be nondecreasing in each index, so that the loops can stop at the
// first index past the bound (value(m, 0, 0) bounds every value(m, n, p)).
template <class Value>
void collect_modes(int dimension, int limit, double bound, const Value& value, std::vector<ExactMode>& out) {
  const int p_limit = dimension == 3 ? limit : 1;
  for (int m = 0; m < limit && value(m, 0, 0) <= bound; ++m) {
    for (int n = 0; n < limit && value(m, n, 0) <= bound; ++n) {
      for (int p = 0; p < p_limit; ++p) {
        const double v = value(m, n, p);
        if (v > bound) break;
        const int zeros = (m == 0) + (n == 0) + (dimension == 3 && p == 0);
        if (dimension == 2) {
          if (zeros < 2) out.push_back({v, {m, n, 0}, 0});
        } else if (zeros == 0) {
          // Two polarisations of the same wave vector.
          out.push_back({v, {m, n, p}, 0});
          out.push_back({v, {m, n, p}, 1});
        } else if (zeros == 1) {
          // E along z (TM_z) when the z index is the zero one.
          out.push_back({v, {m, n, p}, p == 0 ? 1 : 0});
        }
      }
    }
  }
}

// The `count` smallest modes: all those up to a bound that doubles until
// there are enough (or, with `all` the largest value, until every mode is
// in), then sorted and cut. Cutting a complete list up to the bound cannot
// drop a mode that is smaller than one kept.
template <class Value>
std::vector<ExactMode> smallest_modes(int dimension, int limit, double first_bound, double all, std::size_t count,
                                      const Value& value) {
  std::vector<ExactMode> modes;
  if (count == 0) return modes;
  for (double bound = first_bound;; bound *= 2) {
    modes.clear();
    collect_modes(dimension, limit, bound, value, modes);
    if (modes.size() >= count || bound >= all) break;
  }
  std::sort(modes.begin(), modes.end(), mode_less);
  if (modes.size() > count) modes.resize(count);
  return modes;
}

// --- Slab-loaded cavity ------------------------------------------------------

// One 1D problem of the slab cavity (header): LSE or LSM for one kt².
// Both are (P y')' + (λ W − Q) y = 0 with, per layer, constant P, W, Q and
// s² = (λ W − Q)/P = λ ε − kt²: LSE P = 1, W = ε, Q = kt², Dirichlet;
// LSM P = 1/ε, W = 1, Q = kt²/ε, Neumann. y and v = P y' are continuous.
struct SlabProblem {
  double eps, a;
  bool lse;
  double kt2;
  double p_dielectric() const { return lse ? 1.0 : 1.0 / eps; }
};

// The Prüfer angle θ = atan2(y, P y') at distance L from a wall, of the
// solution with y = 0 (dirichlet) or P y' = 0 there, in a layer with
// constant coefficients; continuous in L from θ = 0 or π/2 at the wall, so
// that it passes kπ at each zero of y. Exact, no integration:
// oscillatory (s² > 0): y ∝ sin ψ and P y' ∝ P s cos ψ with ψ = s L (+ π/2),
// so θ lies in the same quarter turn as ψ; evanescent: y ∝ sinh, cosh (or
// cosh, sinh) of q L, written through tanh so that nothing overflows.
double wall_angle(bool dirichlet, double s2, double p_coefficient, double length) {
  if (s2 > 0) {
    const double s = std::sqrt(s2);
    const double psi = s * length + (dirichlet ? 0.0 : pi / 2);
    const double k = std::floor(psi / pi);
    const double r = psi - k * pi;
    return k * pi + std::atan2(std::sin(r), p_coefficient * s * std::cos(r));
  }
  const double q = std::sqrt(-s2);
  const double t = q > 0 ? std::tanh(q * length) / q : length;  // sinh(qL) / (q cosh(qL))
  return dirichlet ? std::atan2(t, p_coefficient) : std::atan2(1.0, p_coefficient * q * q * t);
}

// θ_0(a) − θ_1(a) of the solutions satisfying the wall conditions at z = 0
// and at z = 1 (the latter's angle taken backwards from θ_1(1) = 0 or
// −π/2): continuous and increasing in λ, in (0, π) below the smallest
// eigenvalue and equal to jπ at the j-th (j = 1, 2, ...), where the two
// solutions match at the interface. Each side is a closed form from its
// own wall, so no whole turns have to be carried across the interface;
// shooting through both layers from one wall (shot_angle) gives the same
// roots but has to track the turns through each layer.
double matching_angle(const SlabProblem& problem, double lambda) {
  return wall_angle(problem.lse, lambda * problem.eps - problem.kt2, problem.p_dielectric(), problem.a) +
         wall_angle(problem.lse, lambda - problem.kt2, 1.0, 1.0 - problem.a);
}

// The number of eigenvalues below λ (at an eigenvalue, up to rounding).
long long eigenvalues_below(const SlabProblem& problem, double lambda) {
  return static_cast<long long>(std::floor(matching_angle(problem, lambda) / pi));
}

// The j-th eigenvalue, given lo below it and hi at or above it: bisection
// on the matching angle until the bracket cannot shrink (about 1e-16
// relative); the angle is monotone, so the root cannot escape.
double eigenvalue(const SlabProblem& problem, long long j, double lo, double hi) {
  const double target = static_cast<double>(j) * pi;
  for (int iteration = 0; iteration < 400; ++iteration) {
    const double mid = lo + (hi - lo) / 2;
    if (mid <= lo || mid >= hi) break;
    (matching_angle(problem, mid) < target ? lo : hi) = mid;
  }
  return lo + (hi - lo) / 2;
}

// The Prüfer angle at z = 1 of the solution shot from z = 0 through both
// layers (transfer across each layer in closed form): an independent
// route to the same count, used to check the eigenvalues found. Accurate
// away from eigenvalues, which is where it is used.
double shot_angle(const SlabProblem& problem, double lambda) {
  double y = problem.lse ? 0.0 : 1.0, v = problem.lse ? 1.0 : 0.0;
  double theta = problem.lse ? 0.0 : pi / 2;
  const auto layer = [&](double s2, double p_coefficient, double length) {
    if (s2 > 0) {
      // y = A sin ψ, v = A ρ cos ψ, and ψ advances by s L; ψ is in the same
      // quarter turn as θ, which fixes its whole turns.
      const double s = std::sqrt(s2), rho = p_coefficient * s;
      double psi = std::atan2(rho * y, v);
      psi = theta + std::remainder(psi - theta, 2 * pi) + s * length;
      y = std::sin(psi);
      v = rho * std::cos(psi);
      const double k = std::floor(psi / pi), r = psi - k * pi;
      theta = k * pi + std::atan2(std::sin(r), rho * std::cos(r));
      return;
    }
    // The transfer matrix divided by cosh(qL) > 0 (a positive factor does
    // not change the angle).
    const double q = std::sqrt(-s2);
    const double t = q > 0 ? std::tanh(q * length) / q : length;
    const double y1 = y + t * v / p_coefficient, v1 = p_coefficient * q * q * t * y + v;
    const double norm = std::hypot(y1, v1);
    y = y1 / norm;
    v = v1 / norm;
    // Here θ never falls through a multiple of π (a zero) nor rises
    // through an odd multiple of π/2, so from [kπ, kπ + π) it ends in
    // (kπ, kπ + 3π/2): a window shorter than a turn.
    const double base = pi * std::floor(theta / pi) - pi / 4;
    double turn = std::fmod(std::atan2(y, v) - base, 2 * pi);
    if (turn < 0) turn += 2 * pi;
    theta = base + turn;
  };
  layer(lambda * problem.eps - problem.kt2, problem.p_dielectric(), problem.a);
  layer(lambda - problem.kt2, 1.0, 1.0 - problem.a);
  return theta;
}

// The number of eigenvalues below λ from shot_angle: the shot solution's
// zeros in (0, 1) for LSE (θ(1) between jπ and (j + 1)π); for LSM, whose
// eigenvalues are at θ(1) = π/2 + jπ, the half turns past π/2.
long long shot_count(const SlabProblem& problem, double lambda) {
  const double turns = shot_angle(problem, lambda) / pi;
  return static_cast<long long>(std::floor(problem.lse ? turns : turns + 0.5));
}

// A 1D problem with its transverse indices and a lower bound of its
// eigenvalues (the Rayleigh quotient with ε ≤ max(ε, 1), and for LSE
// ∫f'² ≥ π²∫f²).
struct SlabFamily {
  SlabProblem problem;
  int m, n;
  double lower;
};

// Every family whose lower bound is at most `bound`.
std::vector<SlabFamily> slab_families(double eps, double a, double bound) {
  const double eps_max = std::max(eps, 1.0);
  std::vector<SlabFamily> families;
  for (int m = 0; pi * pi * m * m / eps_max <= bound; ++m) {
    for (int n = 0;; ++n) {
      const double kt2 = pi * pi * (static_cast<double>(m) * m + static_cast<double>(n) * n);
      const double lse_lower = (pi * pi + kt2) / eps_max, lsm_lower = kt2 / eps_max;
      if (lsm_lower > bound) break;
      if ((m > 0 || n > 0) && lse_lower <= bound) families.push_back({{eps, a, true, kt2}, m, n, lse_lower});
      if (m > 0 && n > 0) families.push_back({{eps, a, false, kt2}, m, n, lsm_lower});
    }
  }
  return families;
}

// The eigenvalues of one family below `bound`, ascending, each checked
// against the shot count at the midpoints between consecutive ones: had
// the matching angle skipped one, the shot solution would gain two zeros
// between the neighbours found.
std::vector<double> family_eigenvalues(const SlabFamily& family, double bound) {
  const SlabProblem& problem = family.problem;
  const long long total = eigenvalues_below(problem, bound);
  const double start = family.lower / 2;  // strictly below every eigenvalue
  std::vector<double> values;
  double lo = start;
  for (long long j = 1; j <= total; ++j) {
    values.push_back(eigenvalue(problem, j, lo, bound));
    lo = values.back();
  }
  const auto fail = [&](const std::string& what) {
    throw std::runtime_error("slab cavity (eps " + number(problem.eps) + ", a " + number(problem.a) + ", " +
                             (problem.lse ? "LSE" : "LSM") + " " + std::to_string(family.m) + "," +
                             std::to_string(family.n) + "): " + what);
  };
  if (eigenvalues_below(problem, start) != 0) fail("eigenvalues below the Rayleigh bound " + number(family.lower));
  for (std::size_t j = 0; j < values.size(); ++j) {
    const double below = j == 0 ? (start + values[0]) / 2 : (values[j - 1] + values[j]) / 2;
    if (j > 0 && !(values[j] > values[j - 1])) {
      fail("eigenvalues " + std::to_string(j) + " and " + std::to_string(j + 1) + " are not distinct");
    }
    const long long shot = shot_count(problem, below);
    if (shot != static_cast<long long>(j)) {
      fail("the solution shot at omega^2 = " + number(below) + " counts " + std::to_string(shot) +
           " eigenvalues below it, the interface matching " + std::to_string(j));
    }
  }
  return values;
}

}  // namespace

std::vector<ExactMode> cavity_exact_modes(int dimension, std::size_t count) {
  check_dimension(dimension);
  // From the integer m² + n² + p², so that equal sums give equal values.
  const auto value = [](int m, int n, int p) {
    return pi * pi * static_cast<double>(static_cast<long long>(m) * m + static_cast<long long>(n) * n +
                                         static_cast<long long>(p) * p);
  };
  return smallest_modes(dimension, std::numeric_limits<int>::max(), 4 * pi * pi,
                        std::numeric_limits<double>::infinity(), count, value);
}

std::vector<ExactMode> yee_modes(int dimension, int cells, std::size_t count) {
  check_dimension(dimension);
  if (cells < 1) throw InputError("Yee lattice with " + std::to_string(cells) + " cells per side: it needs at least 1");
  // In floating point: (cells − 1)³ overflows long long for large grids,
  // and any count the caller can hold is then far below the total.
  const double c = cells - 1.0;
  const double available = dimension == 3 ? 2 * c * c * c + 3 * c * c : (c + 1) * (c + 1) - 1;
  if (static_cast<double>(count) > available) {
    throw InputError("the Yee lattice with " + std::to_string(cells) + " cells per side has only " +
                     number(available) + " nonzero " + std::to_string(dimension) + "D cavity modes, not " +
                     std::to_string(count));
  }
  const double h = 1.0 / cells;
  const auto term = [h](int m) {
    const double s = std::sin(m * pi * h / 2);
    return 4 / (h * h) * s * s;
  };
  // Terms added smallest first: permutations of an index give one value.
  const auto value = [&term](int m, int n, int p) {
    std::array<double, 3> t = {term(m), term(n), term(p)};
    std::sort(t.begin(), t.end());
    return (t[0] + t[1]) + t[2];
  };
  const double all = value(cells - 1, cells - 1, dimension == 3 ? cells - 1 : 0);
  return smallest_modes(dimension, cells, 4 * pi * pi, all, count, value);
}

std::vector<ExactMode> slab_cavity_modes(double eps, double a, std::size_t count) {
  if (!std::isfinite(eps) || !(eps > 0)) {
    throw InputError("slab permittivity " + number(eps) + " is not valid: it must be finite and positive");
  }
  if (!(a > 0 && a < 1)) {
    throw InputError("slab thickness " + number(a) + " is not valid: it must be strictly between 0 and 1");
  }
  std::vector<ExactMode> modes;
  if (count == 0) return modes;

  // A bound with at least `count` eigenvalues below it, by doubling from
  // below the smallest possible one; counting is cheap (one angle per
  // family).
  double bound = pi * pi / std::max(eps, 1.0);
  for (int doubling = 0;; ++doubling, bound *= 2) {
    if (doubling > 200) throw std::runtime_error("slab cavity: no bound with " + std::to_string(count) + " modes");
    long long total = 0;
    for (const SlabFamily& family : slab_families(eps, a, bound)) total += eigenvalues_below(family.problem, bound);
    if (total >= static_cast<long long>(count)) break;
  }
  // A margin far above rounding, so that no eigenvalue at or just below
  // the bound is in or out by chance (a multiplet cut by index, below).
  bound *= 1 + 1e-9;

  for (const SlabFamily& family : slab_families(eps, a, bound)) {
    const std::vector<double> values = family_eigenvalues(family, bound);
    for (std::size_t j = 0; j < values.size(); ++j) {
      const int rank = static_cast<int>(family.problem.lse ? j + 1 : j);
      modes.push_back({values[j], {family.m, family.n, rank}, family.problem.lse ? 0 : 1});
    }
  }
  std::sort(modes.begin(), modes.end(), mode_less);
  // Degenerate values differ in their last bits by chance: a run within
  // 1e-12 relative of its first value is listed by index, as in the empty
  // cube (and exactly its order at eps = 1).
  for (std::size_t first = 0; first < modes.size();) {
    std::size_t last = first + 1;
    while (last < modes.size() && modes[last].omega2 <= modes[first].omega2 * (1 + 1e-12)) ++last;
    std::sort(modes.begin() + static_cast<std::ptrdiff_t>(first), modes.begin() + static_cast<std::ptrdiff_t>(last),
              index_less);
    first = last;
  }
  if (modes.size() > count) modes.resize(count);
  return modes;
}

// --- Probe signal ------------------------------------------------------------

ProbeSpectrum probe_spectrum(const std::vector<double>& signal, double dt, double relative_threshold,
                             double omega_max) {
  const std::size_t n = signal.size();
  if (n < 16) {
    throw InputError("probe signal of " + std::to_string(n) + " samples is too short for a spectrum: it needs at least 16");
  }
  if (!std::isfinite(dt) || !(dt > 0)) {
    throw InputError("probe time step " + number(dt) + " is not valid: it must be finite and positive");
  }
  if (!std::isfinite(relative_threshold) || relative_threshold < 0) {
    throw InputError("peak threshold " + number(relative_threshold) + " is not valid: it must be finite and >= 0");
  }
  if (std::isnan(omega_max) || !(omega_max > 0)) {
    throw InputError("spectrum band limit omega_max " + number(omega_max) + " is not valid: it must be positive");
  }
  double mean = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(signal[i])) {
      throw InputError("probe signal sample " + std::to_string(i) + " is " + number(signal[i]) + ": not finite");
    }
    mean += signal[i];
  }
  mean /= static_cast<double>(n);

  // Zero padding to ≥ 8N only interpolates the spectrum (it adds no
  // resolution); it makes the three-bin parabola accurate and keeps side
  // lobes from hiding between bins.
  std::size_t size = 1;
  while (size < 8 * n) size *= 2;
  std::vector<double> windowed(size, 0.0);
  double window_sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = std::sin(pi * static_cast<double>(i) / static_cast<double>(n - 1));
    windowed[i] = s * s * (signal[i] - mean);
    window_sum += s * s;
  }
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  std::vector<std::complex<double>> transform;
  fft.fwd(transform, windowed);
  std::vector<double> magnitude(transform.size());
  for (std::size_t k = 0; k < transform.size(); ++k) magnitude[k] = std::abs(transform[k]);

  ProbeSpectrum spectrum;
  spectrum.resolution = 2 * pi / (static_cast<double>(n) * dt);
  const double bin = 2 * pi / (static_cast<double>(size) * dt);
  const double nyquist = pi / dt;
  // Bins 1 .. last, each with a neighbour on either side, below omega_max.
  std::size_t last = magnitude.size() - 2;
  while (last >= 1 && static_cast<double>(last) * bin >= omega_max) --last;
  if (last < 1) return spectrum;
  const double largest = *std::max_element(magnitude.begin() + 1, magnitude.begin() + static_cast<std::ptrdiff_t>(last) + 1);
  if (!(largest > 0)) return spectrum;

  struct Candidate {
    std::size_t k;
    double omega, magnitude, amplitude;
  };
  std::vector<Candidate> candidates;
  for (std::size_t k = 1; k <= last; ++k) {
    const double here = magnitude[k];
    if (!(here > magnitude[k - 1] && here > magnitude[k + 1] && here >= relative_threshold * largest)) continue;
    // The log-magnitude of a Hann main lobe is close to a parabola (exact
    // for a Gaussian window), far closer than the magnitude itself.
    double offset = 0, peak = here;
    if (magnitude[k - 1] > 0 && magnitude[k + 1] > 0) {
      const double l0 = std::log(here), lm = std::log(magnitude[k - 1]), lp = std::log(magnitude[k + 1]);
      offset = 0.5 * (lm - lp) / (lm - 2 * l0 + lp);
      peak = std::exp(l0 - 0.25 * (lm - lp) * offset);
    }
    candidates.push_back({k, (static_cast<double>(k) + offset) * bin, here, 2 * peak / window_sum});
  }

  // Leakage: strongest first, a candidate within twice the side-lobe
  // envelope of a stronger accepted peak (or of ω = 0, or of a peak's
  // mirror image at −ω or beyond Nyquist) is a side lobe of it.
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return x.magnitude != y.magnitude ? x.magnitude > y.magnitude : x.k < y.k;
  });
  std::vector<Candidate> accepted;
  if (magnitude[0] > magnitude[1]) accepted.push_back({0, 0.0, magnitude[0], 0.0});  // the mean's remnant, not reported
  const auto leakage = [&](const Candidate& weak, const Candidate& strong) {
    const double distance = std::min({std::abs(weak.omega - strong.omega), weak.omega + strong.omega,
                                      std::abs(2 * nyquist - weak.omega - strong.omega)});
    const double u = distance / spectrum.resolution;
    return u >= 2 && weak.magnitude <= 2 * strong.magnitude / (pi * u * (u * u - 1));
  };
  for (const Candidate& candidate : candidates) {
    if (std::none_of(accepted.begin(), accepted.end(),
                     [&](const Candidate& strong) { return leakage(candidate, strong); })) {
      accepted.push_back(candidate);
    }
  }
  for (const Candidate& peak : accepted) {
    if (peak.k > 0) spectrum.peaks.push_back({peak.omega, peak.amplitude});
  }
  std::sort(spectrum.peaks.begin(), spectrum.peaks.end(),
            [](const SpectralPeak& x, const SpectralPeak& y) { return x.omega < y.omega; });
  return spectrum;
}

std::optional<SpectralPeak> nearest_peak(const ProbeSpectrum& spectrum, double omega) {
  std::optional<SpectralPeak> best;
  for (const SpectralPeak& peak : spectrum.peaks) {
    // Ascending, so a strict < keeps the lower of two equally near.
    if (!best || std::abs(peak.omega - omega) < std::abs(best->omega - omega)) best = peak;
  }
  return best;
}

// --- Time stepping -------------------------------------------------------------

double leapfrog_frequency(double omega, double dt) {
  if (!std::isfinite(dt) || !(dt > 0)) {
    throw InputError("leapfrog time step " + number(dt) + " is not valid: it must be finite and positive");
  }
  if (!std::isfinite(omega) || omega < 0) {
    throw InputError("angular frequency " + number(omega) + " is not valid: it must be finite and >= 0");
  }
  const double half = omega * dt / 2;
  if (half > 1) {
    throw InputError("leapfrog with time step " + number(dt) + " is unstable for angular frequency " + number(omega) +
                     ": omega*dt/2 = " + number(half) + " > 1 (the time step must be at most 2/omega = " +
                     number(2 / omega) + ")");
  }
  return 2 / dt * std::asin(half);
}

}  // namespace dec::cli::maxwell
