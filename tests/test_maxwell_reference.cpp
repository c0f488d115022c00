// The cavity demo's reference values (apps/maxwell_reference.hpp): the
// empty cavity's modes against a brute-force enumeration and their known
// multiplets, the Yee lattice's values converging to them at second order,
// the slab-loaded cavity against the empty one at eps = 1 and against an
// independent finite-difference solution of the same 1D problems, the
// probe spectrum's peaks against signals with known frequencies, and the
// leapfrog frequency against a leapfrog run.

#include "maxwell_reference.hpp"

#include "test_support.hpp"

#include <dec/error.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <tuple>
#include <vector>

namespace {

using dec::cli::maxwell::cavity_exact_modes;
using dec::cli::maxwell::ExactMode;
using dec::cli::maxwell::leapfrog_frequency;
using dec::cli::maxwell::nearest_peak;
using dec::cli::maxwell::probe_spectrum;
using dec::cli::maxwell::slab_cavity_modes;
using dec::cli::maxwell::yee_modes;
using dec::test::expect_input_error;

const double pi = 3.14159265358979323846;

using Key = std::tuple<int, int, int, int>;  // m, n, p, family

Key key(const ExactMode& mode) { return {mode.index[0], mode.index[1], mode.index[2], mode.family}; }

// (value / π², how many) runs of a sorted list.
std::vector<std::pair<double, int>> multiplets(const std::vector<ExactMode>& modes) {
  std::vector<std::pair<double, int>> runs;
  for (const ExactMode& mode : modes) {
    const double v = mode.omega2 / (pi * pi);
    if (runs.empty() || std::abs(runs.back().first - v) > 1e-9 * v) {
      runs.push_back({v, 1});
    } else {
      ++runs.back().second;
    }
  }
  return runs;
}

void expect_multiplets(const std::vector<ExactMode>& modes, const std::vector<std::pair<double, int>>& expected) {
  const auto runs = multiplets(modes);
  ASSERT_EQ(runs.size(), expected.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_NEAR(runs[i].first, expected[i].first, 1e-12) << "multiplet " << i;
    EXPECT_EQ(runs[i].second, expected[i].second) << "multiplet " << i << " at " << expected[i].first << " pi^2";
  }
}

// --- Empty cavity ------------------------------------------------------------

TEST(CavityExactModes, CubeMultiplets) {
  const auto modes = cavity_exact_modes(3, 20);
  ASSERT_EQ(modes.size(), 20u);
  expect_multiplets(modes, {{2, 3}, {3, 2}, {5, 6}, {6, 6}, {8, 3}});
  // The next multiplet: (1,2,2) and its permutations, two polarisations
  // each; (3,0,0) has two zero indices and is no mode.
  expect_multiplets(cavity_exact_modes(3, 26), {{2, 3}, {3, 2}, {5, 6}, {6, 6}, {8, 3}, {9, 6}});
  // (1,1,1): once per family; (1,1,0) is TM_z only, (1,0,1) TE_z only.
  EXPECT_EQ(key(modes[3]), Key(1, 1, 1, 0));
  EXPECT_EQ(key(modes[4]), Key(1, 1, 1, 1));
  EXPECT_EQ(key(modes[0]), Key(0, 1, 1, 0));
  EXPECT_EQ(key(modes[1]), Key(1, 0, 1, 0));
  EXPECT_EQ(key(modes[2]), Key(1, 1, 0, 1));
  EXPECT_DOUBLE_EQ(modes[0].omega2, 2 * pi * pi);
}

TEST(CavityExactModes, SquareMultiplets) {
  const auto modes = cavity_exact_modes(2, 12);
  expect_multiplets(modes, {{1, 2}, {2, 1}, {4, 2}, {5, 2}, {8, 1}, {9, 2}, {10, 2}});
  for (const ExactMode& mode : modes) {
    EXPECT_EQ(mode.family, 0);
    EXPECT_EQ(mode.index[2], 0);
  }
}

// Against every index up to 12 per direction, sorted the same way; the
// count cuts the 3D list inside a multiplet (the smallest indices stay).
TEST(CavityExactModes, AgreesWithBruteForce) {
  for (const int dimension : {2, 3}) {
    std::vector<std::pair<long long, Key>> all;
    const int top = 12;
    for (int m = 0; m <= top; ++m) {
      for (int n = 0; n <= top; ++n) {
        for (int p = 0; p <= (dimension == 3 ? top : 0); ++p) {
          const int zeros = (m == 0) + (n == 0) + (dimension == 3 && p == 0);
          const long long sum = m * m + n * n + p * p;
          if (dimension == 2 && zeros < 2) all.push_back({sum, {m, n, p, 0}});
          if (dimension == 3 && zeros == 0) {
            all.push_back({sum, {m, n, p, 0}});
            all.push_back({sum, {m, n, p, 1}});
          }
          if (dimension == 3 && zeros == 1) all.push_back({sum, {m, n, p, p == 0 ? 1 : 0}});
        }
      }
    }
    std::sort(all.begin(), all.end());
    const std::size_t count = dimension == 3 ? 301 : 100;  // well inside m² + n² + p² ≤ 144
    ASSERT_LT(all[count].first, top * top);
    const auto modes = cavity_exact_modes(dimension, count);
    ASSERT_EQ(modes.size(), count);
    for (std::size_t i = 0; i < count; ++i) {
      EXPECT_EQ(key(modes[i]), all[i].second) << dimension << "D mode " << i;
      EXPECT_EQ(modes[i].omega2, pi * pi * static_cast<double>(all[i].first)) << dimension << "D mode " << i;
    }
  }
}

TEST(CavityExactModes, Errors) {
  EXPECT_TRUE(cavity_exact_modes(3, 0).empty());
  expect_input_error([] { cavity_exact_modes(1, 5); }, {"dimension 1", "2 or 3"});
  expect_input_error([] { cavity_exact_modes(4, 5); }, {"dimension 4"});
}

// --- Yee lattice ---------------------------------------------------------------

TEST(YeeModes, SecondOrderBelowTheExactValues) {
  const auto exact = cavity_exact_modes(3, 20);
  const auto coarse = yee_modes(3, 16, 20), fine = yee_modes(3, 32, 20);
  ASSERT_EQ(coarse.size(), 20u);
  ASSERT_EQ(fine.size(), 20u);
  for (std::size_t i = 0; i < 20; ++i) {
    EXPECT_EQ(key(fine[i]), key(exact[i])) << i;
    EXPECT_EQ(key(coarse[i]), key(exact[i])) << i;
    const double e_coarse = exact[i].omega2 - coarse[i].omega2, e_fine = exact[i].omega2 - fine[i].omega2;
    EXPECT_GT(e_fine, 0) << i;
    // ω² − ω_h² = h² Σ k_i⁴ / 12 + O(h⁴).
    double k4 = 0;
    for (const int m : exact[i].index) k4 += std::pow(m * pi, 4);
    EXPECT_NEAR(e_fine / (k4 / (12.0 * 32 * 32)), 1, 0.01) << i;
    EXPECT_NEAR(e_coarse / e_fine, 4, 0.05) << i;
  }
  // 2D likewise.
  const auto square = yee_modes(2, 64, 7), square_exact = cavity_exact_modes(2, 7);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(key(square[i]), key(square_exact[i]));
    EXPECT_LT(square[i].omega2, square_exact[i].omega2);
    EXPECT_NEAR(square[i].omega2 / square_exact[i].omega2, 1, 2e-3);
  }
}

// The whole lattice: c = 4 cells has 2·3³ + 3·3² = 81 modes, indices ≤ 3,
// the largest (3,3,3) at 3 × (4/h²) sin²(3π/8).
TEST(YeeModes, AllModesOfASmallLattice) {
  const auto modes = yee_modes(3, 4, 81);
  ASSERT_EQ(modes.size(), 81u);
  for (std::size_t i = 0; i < modes.size(); ++i) {
    for (const int m : modes[i].index) EXPECT_LE(m, 3);
    if (i > 0) {
      EXPECT_LE(modes[i - 1].omega2, modes[i].omega2);
    }
  }
  const double s = std::sin(3 * pi / 8);
  EXPECT_NEAR(modes.back().omega2, 3 * 4 * 16 * s * s, 1e-12);
  // Permutations are exactly equal: (0,1,1), (1,0,1), (1,1,0) at the start.
  EXPECT_EQ(modes[0].omega2, modes[1].omega2);
  EXPECT_EQ(modes[1].omega2, modes[2].omega2);
  EXPECT_EQ(yee_modes(2, 3, 8).size(), 8u);
}

TEST(YeeModes, Errors) {
  expect_input_error([] { yee_modes(3, 2, 6); }, {"2 cells", "only 5", "not 6"});
  expect_input_error([] { yee_modes(2, 3, 9); }, {"only 8"});
  expect_input_error([] { yee_modes(3, 0, 1); }, {"0 cells"});
  expect_input_error([] { yee_modes(1, 8, 1); }, {"dimension 1"});
  EXPECT_TRUE(yee_modes(3, 1, 0).empty());
}

// --- Slab-loaded cavity -----------------------------------------------------------

// eps = 1: the empty cube, values and labels, in the same order; at a = 0.5
// half the eigenfunctions vanish at the interface (a degenerate case for a
// zero count), and 60 cuts the 17π² multiplet.
TEST(SlabCavityModes, EmptyCubeAtUnitPermittivity) {
  const auto exact = cavity_exact_modes(3, 60);
  for (const double a : {0.5, 0.3, 0.01}) {
    const auto modes = slab_cavity_modes(1, a, 60);
    ASSERT_EQ(modes.size(), 60u);
    double worst = 0;
    for (std::size_t i = 0; i < 60; ++i) {
      EXPECT_EQ(key(modes[i]), key(exact[i])) << "a " << a << " mode " << i;
      worst = std::max(worst, std::abs(modes[i].omega2 / exact[i].omega2 - 1));
    }
    EXPECT_LT(worst, 1e-10) << "a " << a;
    std::cout << "[ slab eps=1 a=" << a << " ] largest relative difference from the cube: " << worst << "\n";
  }
}

// The same 1D problems by finite differences (nodes at z = i/N, the
// interface on a node, coefficients averaged over each node's dual cell:
// linear elements with lumped mass, second order), lowest eigenvalues by
// Sturm-sequence bisection of the symmetric tridiagonal matrix.
struct Tridiagonal {
  std::vector<double> diagonal, off;  // off[i] couples i and i + 1
};

// Eigenvalues below x: negative pivots of T − x I = L D Lᵀ.
int below(const Tridiagonal& t, double x) {
  int count = 0;
  double pivot = 1;
  for (std::size_t i = 0; i < t.diagonal.size(); ++i) {
    const double coupling = i == 0 ? 0 : t.off[i - 1] * t.off[i - 1] / pivot;
    pivot = t.diagonal[i] - x - coupling;
    if (pivot == 0) pivot = -1e-300;
    if (pivot < 0) ++count;
  }
  return count;
}

double kth_eigenvalue(const Tridiagonal& t, int k, double lo, double hi) {
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = (lo + hi) / 2;
    (below(t, mid) >= k ? hi : lo) = mid;
  }
  return (lo + hi) / 2;
}

// LSE: −f'' + kt² f = λ ε f, f(0) = f(1) = 0; unknowns at the interior nodes.
Tridiagonal lse_matrix(double eps, int interface, int nodes, double kt2) {
  const double h = 1.0 / nodes;
  const auto mass = [&](int i) { return i < interface ? eps : i > interface ? 1.0 : (eps + 1) / 2; };
  Tridiagonal t;
  for (int i = 1; i < nodes; ++i) {
    t.diagonal.push_back((2 / (h * h) + kt2) / mass(i));
    if (i + 1 < nodes) t.off.push_back(-1 / (h * h * std::sqrt(mass(i) * mass(i + 1))));
  }
  return t;
}

// LSM: −(g'/ε)' + (kt²/ε) g = λ g, g' = 0 at both ends; every node.
Tridiagonal lsm_matrix(double eps, int interface, int nodes, double kt2) {
  const double h = 1.0 / nodes;
  const auto edge = [&](int i) { return i < interface ? 1 / eps : 1.0; };  // 1/ε on (z_i, z_{i+1})
  const auto weight = [&](int i) { return i == 0 || i == nodes ? h / 2 : h; };
  Tridiagonal t;
  for (int i = 0; i <= nodes; ++i) {
    double stiff = 0, potential = 0;  // ∫ over the dual cell of 1/ε, times kt²
    if (i > 0) stiff += edge(i - 1) / h, potential += edge(i - 1) * h / 2;
    if (i < nodes) stiff += edge(i) / h, potential += edge(i) * h / 2;
    t.diagonal.push_back((stiff + kt2 * potential) / weight(i));
    if (i < nodes) t.off.push_back(-edge(i) / (h * std::sqrt(weight(i) * weight(i + 1))));
  }
  return t;
}

TEST(SlabCavityModes, AgreesWithFiniteDifferences) {
  const double eps = 4, a = 0.3;
  const auto modes = slab_cavity_modes(eps, a, 60);
  const auto value = [&](int m, int n, int p, int family) {
    for (const ExactMode& mode : modes) {
      if (key(mode) == Key(m, n, p, family)) return mode.omega2;
    }
    ADD_FAILURE() << "no mode " << m << "," << n << "," << p << " family " << family << " among the first 60";
    return std::numeric_limits<double>::quiet_NaN();
  };
  struct Case {
    int m, n, family;
  };
  double worst_4000 = 0, worst_richardson = 0;
  for (const Case c : {Case{1, 0, 0}, Case{1, 1, 0}, Case{1, 1, 1}}) {
    const double kt2 = pi * pi * (c.m * c.m + c.n * c.n);
    for (int rank = 1; rank <= 3; ++rank) {
      const int p = c.family == 0 ? rank : rank - 1;
      const double reference = value(c.m, c.n, p, c.family);
      std::vector<double> fd;
      for (const int nodes : {1000, 2000, 4000}) {
        const int interface = static_cast<int>(std::lround(a * nodes));
        const Tridiagonal t =
            c.family == 0 ? lse_matrix(eps, interface, nodes, kt2) : lsm_matrix(eps, interface, nodes, kt2);
        fd.push_back(kth_eigenvalue(t, rank, 0, 4 * reference));
      }
      const double e1 = fd[0] - reference, e2 = fd[1] - reference, e3 = fd[2] - reference;
      const double richardson = (4 * fd[2] - fd[1]) / 3;
      EXPECT_LT(std::abs(e3 / reference), 1e-4) << c.m << c.n << " family " << c.family << " rank " << rank;
      // Second order, where the error is well above the rounding of the
      // FD eigenvalue (~1e-10 here; the lowest LSM mode, nearly constant
      // in z, has an FD error of only 4e-9 at 4000 cells).
      if (std::abs(e3 / reference) > 1e-8) {
        EXPECT_NEAR(e1 / e2, 4, 0.1) << c.m << c.n << " family " << c.family << " rank " << rank;
        EXPECT_NEAR(e2 / e3, 4, 0.1) << c.m << c.n << " family " << c.family << " rank " << rank;
      }
      EXPECT_LT(std::abs(richardson / reference - 1), 1e-9) << c.m << c.n << " family " << c.family << " rank " << rank;
      worst_4000 = std::max(worst_4000, std::abs(e3 / reference));
      worst_richardson = std::max(worst_richardson, std::abs(richardson / reference - 1));
    }
  }
  std::cout << "[ slab eps=4 a=0.3 vs FD ] 4000 cells: " << worst_4000 << " relative, Richardson 2000/4000: "
            << worst_richardson << "\n";
}

// Extreme contrasts: no failure of the count checks, positive values in
// order (to the 1e-12 of the tie rule), labels that make sense.
TEST(SlabCavityModes, ExtremeContrast) {
  for (const double eps : {1e-2, 1e4}) {
    for (const double a : {0.5, 0.1, 0.9}) {
      const auto modes = slab_cavity_modes(eps, a, 60);
      ASSERT_EQ(modes.size(), 60u) << eps << " " << a;
      for (std::size_t i = 0; i < modes.size(); ++i) {
        EXPECT_GT(modes[i].omega2, 0);
        EXPECT_TRUE(std::isfinite(modes[i].omega2));
        if (i > 0) {
          EXPECT_LE(modes[i - 1].omega2, modes[i].omega2 * (1 + 1e-12)) << eps << " " << a << " " << i;
        }
        const auto [m, n, p] = modes[i].index;
        if (modes[i].family == 0) {
          EXPECT_TRUE(m + n > 0 && p >= 1);
        } else {
          EXPECT_TRUE(m >= 1 && n >= 1 && p >= 0);
        }
      }
    }
  }
}

// More dielectric lowers every eigenvalue (min-max: ε only in the
// denominator of the LSE Rayleigh quotient, 1/ε in the LSM numerator):
// both each labelled mode and each value of the sorted list.
TEST(SlabCavityModes, DecreaseWithPermittivity) {
  const double a = 0.4;
  std::vector<std::map<Key, double>> by_key;
  std::vector<std::vector<ExactMode>> lists;
  for (const double eps : {1.0, 4.0, 16.0}) {
    lists.push_back(slab_cavity_modes(eps, a, 60));
    by_key.emplace_back();
    for (const ExactMode& mode : lists.back()) by_key.back()[key(mode)] = mode.omega2;
  }
  int compared = 0;
  for (const auto& [k, v1] : by_key[0]) {
    const auto at4 = by_key[1].find(k), at16 = by_key[2].find(k);
    if (at4 == by_key[1].end() || at16 == by_key[2].end()) continue;
    EXPECT_LT(at4->second, v1);
    EXPECT_LT(at16->second, at4->second);
    ++compared;
  }
  EXPECT_GE(compared, 40);
  for (std::size_t i = 0; i < 60; ++i) {
    EXPECT_LT(lists[1][i].omega2, lists[0][i].omega2);
    EXPECT_LT(lists[2][i].omega2, lists[1][i].omega2);
  }
}

TEST(SlabCavityModes, Errors) {
  expect_input_error([] { slab_cavity_modes(0, 0.5, 4); }, {"permittivity 0"});
  expect_input_error([] { slab_cavity_modes(-2, 0.5, 4); }, {"permittivity -2"});
  expect_input_error([] { slab_cavity_modes(std::numeric_limits<double>::infinity(), 0.5, 4); }, {"inf"});
  expect_input_error([] { slab_cavity_modes(2, 1, 4); }, {"thickness 1"});
  expect_input_error([] { slab_cavity_modes(2, 0, 4); }, {"thickness 0"});
  expect_input_error([] { slab_cavity_modes(2, std::nan(""), 4); }, {"nan"});
  EXPECT_TRUE(slab_cavity_modes(2, 0.5, 0).empty());
}

// --- Probe spectrum ----------------------------------------------------------------

std::vector<double> cosines(const std::vector<std::array<double, 3>>& terms, std::size_t samples, double dt,
                            double offset = 0) {
  std::vector<double> signal(samples, offset);
  for (std::size_t i = 0; i < samples; ++i) {
    for (const auto& [omega, amplitude, phase] : terms) signal[i] += amplitude * std::cos(omega * i * dt + phase);
  }
  return signal;
}

TEST(ProbeSpectrum, ThreeCosines) {
  const std::size_t samples = 20000;
  const double dt = 0.01;
  const std::vector<std::array<double, 3>> terms = {{3.1, 1, 0}, {4.7, 0.5, 0.3}, {9.0, 0.2, 1.1}};
  const auto signal = cosines(terms, samples, dt, 0.75);
  const auto spectrum = probe_spectrum(signal, dt, 1e-2);
  EXPECT_DOUBLE_EQ(spectrum.resolution, 2 * pi / (samples * dt));
  ASSERT_EQ(spectrum.peaks.size(), 3u);
  double worst_omega = 0, worst_amplitude = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const double error = std::abs(spectrum.peaks[i].omega - terms[i][0]);
    EXPECT_LT(error, spectrum.resolution / 10) << i;
    EXPECT_NEAR(spectrum.peaks[i].amplitude, terms[i][1], 0.01 * terms[i][1]) << i;
    worst_omega = std::max(worst_omega, error / spectrum.resolution);
    worst_amplitude = std::max(worst_amplitude, std::abs(spectrum.peaks[i].amplitude / terms[i][1] - 1));
  }
  std::cout << "[ probe spectrum ] resolution " << spectrum.resolution << ", largest peak error " << worst_omega
            << " resolutions, amplitude " << worst_amplitude << " relative\n";
  // The Hann side lobes (first at 0.027 of its peak) are local maxima
  // above 1e-3; they are recognised as leakage, not reported.
  EXPECT_EQ(probe_spectrum(signal, dt).peaks.size(), 3u);
  // The band limit.
  const auto low = probe_spectrum(signal, dt, 1e-3, 6.0);
  ASSERT_EQ(low.peaks.size(), 2u);
  EXPECT_NEAR(low.peaks[1].omega, 4.7, low.resolution / 10);
  const auto peak = nearest_peak(spectrum, 8.0);
  ASSERT_TRUE(peak.has_value());
  EXPECT_NEAR(peak->omega, 9.0, 0.01);
  EXPECT_FALSE(nearest_peak({{}, 1.0}, 3.0).has_value());
  // Equally near: the lower.
  EXPECT_EQ(nearest_peak({{{1.0, 1.0}, {3.0, 0.5}}, 0.1}, 2.0)->omega, 1.0);
}

// Two modes of equal amplitude: the Hann main lobe is 4π/(N dt) wide
// (2 resolutions). Three resolutions apart they are two peaks at the right
// places whatever their phases; one resolution apart they are not
// resolved: in phase at the middle of the record they make one peak
// between them, in antiphase two peaks pushed outwards (and side peaks).
TEST(ProbeSpectrum, Resolution) {
  const std::size_t samples = 4096;
  const double dt = 0.02, resolution = 2 * pi / (samples * dt);
  for (const double phase : {0.0, 0.4, 1.5, 3.0}) {
    const auto separate =
        probe_spectrum(cosines({{5.0, 1, 0}, {5.0 + 3 * resolution, 1, phase}}, samples, dt), dt, 1e-2);
    ASSERT_EQ(separate.peaks.size(), 2u) << phase;
    EXPECT_NEAR(separate.peaks[0].omega, 5.0, resolution / 10) << phase;
    EXPECT_NEAR(separate.peaks[1].omega, 5.0 + 3 * resolution, resolution / 10) << phase;
  }
  // The relative phase at the middle, t = (N − 1) dt / 2, is phase + π (N − 1)/N.
  const double middle = pi * (samples - 1.0) / samples;
  const auto in_phase =
      probe_spectrum(cosines({{5.0, 1, 0}, {5.0 + resolution, 1, -middle}}, samples, dt), dt, 1e-2);
  ASSERT_EQ(in_phase.peaks.size(), 1u);
  EXPECT_NEAR(in_phase.peaks[0].omega, 5.0 + resolution / 2, resolution / 10);
  const auto antiphase =
      probe_spectrum(cosines({{5.0, 1, 0}, {5.0 + resolution, 1, pi - middle}}, samples, dt), dt, 1e-2);
  for (const auto& peak : antiphase.peaks) {
    EXPECT_GT(std::abs(peak.omega - 5.0), resolution / 5);
    EXPECT_GT(std::abs(peak.omega - 5.0 - resolution), resolution / 5);
  }
}

TEST(ProbeSpectrum, Errors) {
  const std::vector<double> short_signal(15, 1.0);
  expect_input_error([&] { probe_spectrum(short_signal, 0.1); }, {"15 samples", "16"});
  std::vector<double> signal(64, 1.0);
  expect_input_error([&] { probe_spectrum(signal, 0); }, {"time step 0"});
  expect_input_error([&] { probe_spectrum(signal, -1); }, {"time step -1"});
  expect_input_error([&] { probe_spectrum(signal, 0.1, -1); }, {"threshold -1"});
  expect_input_error([&] { probe_spectrum(signal, 0.1, 1e-3, 0); }, {"omega_max 0"});
  signal[17] = std::numeric_limits<double>::quiet_NaN();
  expect_input_error([&] { probe_spectrum(signal, 0.1); }, {"sample 17", "nan"});
  // A constant signal: no peak, no failure.
  EXPECT_TRUE(probe_spectrum(std::vector<double>(64, 2.0), 0.1).peaks.empty());
}

// --- Leapfrog --------------------------------------------------------------------------

TEST(LeapfrogFrequency, FormulaAndLimits) {
  EXPECT_NEAR(leapfrog_frequency(2.0, 1e-3) / 2.0 - 1, 4e-6 / 24, 1e-12);
  EXPECT_DOUBLE_EQ(leapfrog_frequency(2.0, 1.0), pi);  // ω dt/2 = 1: marginal, Nyquist
  EXPECT_EQ(leapfrog_frequency(0, 0.1), 0);
  expect_input_error([] { leapfrog_frequency(2.0, 1.01); }, {"unstable", "1.01"});
  expect_input_error([] { leapfrog_frequency(2.0, 0); }, {"time step 0"});
  expect_input_error([] { leapfrog_frequency(-1, 0.1); }, {"frequency -1"});
}

// A leapfrog run of u'' = −ω² u, analysed like a probe signal: its
// frequency is leapfrog_frequency, not ω (6 resolutions away here).
TEST(LeapfrogFrequency, MatchesALeapfrogRun) {
  const double omega = 3, dt = 0.2;
  const std::size_t steps = 4000;
  std::vector<double> u(steps);
  u[0] = 1;
  u[1] = 1 - omega * omega * dt * dt / 2;
  for (std::size_t i = 2; i < steps; ++i) u[i] = 2 * u[i - 1] - u[i - 2] - omega * omega * dt * dt * u[i - 1];
  const auto spectrum = probe_spectrum(u, dt, 1e-2);
  ASSERT_EQ(spectrum.peaks.size(), 1u);
  const double expected = leapfrog_frequency(omega, dt);
  EXPECT_GT(expected - omega, 5 * spectrum.resolution);
  EXPECT_NEAR(spectrum.peaks[0].omega, expected, spectrum.resolution / 10);
}

}  // namespace
