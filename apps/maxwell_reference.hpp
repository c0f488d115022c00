#pragma once
// Reference values and signal analysis for the electromagnetic cavity demo
// (`dec maxwell`): the exact resonant frequencies of the unit PEC cavity
// (empty, and loaded with a dielectric slab), the values the Yee lattice
// gives for the same modes, the spectrum of a probe signal recorded during
// a time-domain run, and the frequency shift of the leapfrog time step.
// The demo compares what the DEC discretisation computes against these; so
// they are computed independently of the library, from closed forms or 1D
// problems solved to near machine precision. Standard library and Eigen's
// (unsupported) FFT only. Units: c = 1, μ = 1, the cavity is [0,1]^d, and
// "frequency" means angular frequency ω (the eigenvalue of curl curl is ω²).

#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

namespace dec::cli::maxwell {

// --- Cavity modes ------------------------------------------------------

/// One resonant mode of a cavity: ω² (the curl-curl eigenvalue), its
/// integer indices (m, n, p) along x, y, z (unused ones 0) and its family:
/// 0 = TE_z / LSE_z (E_z = 0) or the only family in 2D, 1 = TM_z / LSM_z
/// (H_z = 0). The families are defined with respect to z so that the empty
/// cube and the slab-loaded cube (slab normal z) label modes the same way.
struct ExactMode {
  double omega2;
  std::array<int, 3> index;
  int family;
};

/// The `count` smallest nonzero eigenvalues ω² of curl curl E = ω² E in the
/// unit cavity with perfectly conducting walls (n × E = 0), ascending, each
/// listed as often as its multiplicity; ties are listed by index, then
/// family.
///
/// dimension 3, the unit cube: ω² = π²(m² + n² + p²) with m, n, p ≥ 0 and at
/// most one of them 0 (Pozar, Microwave Engineering, §6.3, rectangular
/// cavity resonators; Jackson, Classical Electrodynamics, §8.7). A field
/// component is a product of one cosine and two sines, so two zero indices
/// make every component vanish. With all three ≥ 1 the wave vector has
/// two transverse polarisations: the triple is listed twice, as TE_z
/// (family 0) and TM_z (family 1). With exactly one index 0 there is one
/// mode: TM_z (family 1) if p = 0 (E along z), TE_z (family 0) otherwise.
/// So 2π² ×3, 3π² ×2, 5π² ×6, 6π² ×6, 8π² ×3, 9π² ×6, ...
///
/// dimension 2, the unit square with E in the plane (TE, H_z the scalar):
/// H_z = cos(mπx)cos(nπy), ω² = π²(m² + n²), m, n ≥ 0 not both 0, each
/// (m, n) once, family 0, index (m, n, 0). So π² ×2, 2π² ×1, 4π² ×2, 5π² ×2,
/// 8π² ×1, 9π² ×2, ...
///
/// Throws dec::InputError for a dimension other than 2 or 3.
std::vector<ExactMode> cavity_exact_modes(int dimension, std::size_t count);

/// The same modes as cavity_exact_modes on the Yee lattice (second-order
/// staggered differences, which is what DEC with the diagonal Hodge star
/// gives on a grid of cubes) with `cells` cells per side, h = 1/cells: the semi-discrete
/// (continuous time) dispersion relation of the Yee scheme,
///   ω_h² = (4/h²) Σ_i sin²(k_i h / 2),  k_i = m_i π,
/// (Taflove & Hagness, Computational Electrodynamics: The FDTD Method,
/// ch. 4, with Δt → 0). The discrete eigenvectors are the continuous ones
/// sampled at the staggered points, so each index runs over
/// 0 ≤ m_i ≤ cells − 1 (m_i = cells makes the field vanish at every sample)
/// and the multiplicities are those of cavity_exact_modes. ω_h² < ω²: the
/// lattice lowers every frequency, by a relative (k h)²/12 per direction
/// for small k h. Ascending by ω_h² (terms summed in a fixed order, so
/// permuted indices give exactly equal values), ties by index, family.
///
/// Throws dec::InputError for a dimension other than 2 or 3, cells < 1, or
/// when the lattice has fewer than `count` modes (3D: 2(c−1)³ + 3(c−1)²,
/// 2D: c² − 1, for c = cells).
std::vector<ExactMode> yee_modes(int dimension, int cells, std::size_t count);

/// The `count` smallest ω² of the unit PEC cube loaded with a dielectric
/// slab: permittivity ε(z) = `eps` for z < a, 1 for z > a, μ = 1.
///
/// With ε depending on z only, every mode is LSE_z or LSM_z (Collin, Field
/// Theory of Guided Waves, 2nd ed., ch. 6, inhomogeneously filled guides;
/// Harrington, Time-Harmonic Electromagnetic Fields, ch. 4, partially
/// filled waveguide), with the transverse dependence of the empty cube and
/// kt² = π²(m² + n²); what is left is a Sturm–Liouville problem in z:
///   LSE (family 0), m, n ≥ 0 not both 0:
///     −f'' + kt² f = ω² ε(z) f on (0,1), f(0) = f(1) = 0,
///     f and f' continuous at z = a (tangential E and H);
///   LSM (family 1), m, n ≥ 1:
///     −(g'/ε)' + (kt²/ε) g = ω² g on (0,1), g'(0) = g'(1) = 0,
///     g and g'/ε continuous at z = a.
/// With ε = 1 these are sin(pπz) (p ≥ 1) and cos(pπz) (p ≥ 0): exactly the
/// list of cavity_exact_modes(3, ·). The index is (m, n, p) with p the rank
/// of the 1D eigenvalue, 1-based for LSE and 0-based for LSM as in the empty
/// cube (the p-th LSE and LSM eigenfunctions have p − 1 and p zeros in
/// (0, 1), Sturm's oscillation theorem).
///
/// Each 1D problem is solved exactly layer by layer (cos/sin or cosh/sinh
/// of s z, s² = ω² ε − kt² in both families), through the Prüfer angle
/// θ = atan2(y, P y') of the solutions that satisfy the wall conditions at
/// z = 0 and z = 1 (P = 1 for LSE, 1/ε for LSM); the mismatch of the two
/// angles at z = a is continuous and increasing in ω² and crosses jπ at
/// the j-th eigenvalue, so it counts the eigenvalues below any ω² and none
/// can be missed, however close (Pryce, Numerical Solution of
/// Sturm–Liouville Problems, 1993). Each eigenvalue is found by
/// bisection to about 1e-15 relative, then checked independently: a
/// solution shot from z = 0 through both layers must have the right
/// number of zeros between consecutive eigenvalues (std::runtime_error if
/// not: it would be a bug, not bad input). A family's smallest eigenvalue
/// is at least (π² + kt²)/max(ε, 1) (LSE) or kt²/max(ε, 1) (LSM), from
/// the Rayleigh quotient; families are added until that bound exceeds the
/// count-th value found. Every value decreases as eps grows (min-max).
///
/// Ascending in ω²; values that agree to 1e-12 relative (degenerate up to
/// rounding, e.g. (m, n) and (n, m), or any tie at eps = 1) are listed by
/// index, then family, as in cavity_exact_modes, so the order and a cut at
/// `count` inside a multiplet are reproducible.
///
/// Throws dec::InputError unless eps is finite and > 0 and 0 < a < 1.
/// Meant for eps from about 1e-2 to 1e4 and count up to a few hundred.
std::vector<ExactMode> slab_cavity_modes(double eps, double a, std::size_t count);

// --- Probe signal --------------------------------------------------------

/// A peak of a magnitude spectrum: its angular frequency and the amplitude
/// of the cosine it stands for (for x(t) = A cos(ω t + φ) well inside the
/// band, `amplitude` ≈ A).
struct SpectralPeak {
  double omega;
  double amplitude;
};

/// The peaks of a probe signal's spectrum, ascending in ω, and the
/// resolution 2π/(N dt) of a signal of N samples (angular frequency; one
/// bin of the unpadded DFT).
struct ProbeSpectrum {
  std::vector<SpectralPeak> peaks;
  double resolution;
};

/// The spectrum of `signal` (samples x_i = x(i dt), i = 0..N−1) and its
/// peaks (Harris, "On the use of windows for harmonic analysis with the
/// discrete Fourier transform", Proc. IEEE 66, 1978):
///   X(ω_k) = Σ_i w_i (x_i − x̄) e^{−i ω_k i dt},  w_i = sin²(π i/(N−1))
/// (the mean x̄ removed, a Hann window), zero-padded to M = the next power
/// of two ≥ 8N, so ω_k = 2πk/(M dt) samples the spectrum 8 or more times
/// per resolution. A peak is a strict local maximum of |X| at 0 < ω_k <
/// omega_max (and below Nyquist, π/dt) with |X| ≥ relative_threshold × the
/// largest |X| there. Its ω and amplitude come from the parabola through
/// the log-magnitudes of the three bins around it (J. O. Smith, Spectral
/// Audio Signal Processing, "quadratic interpolation of spectral peaks"),
/// amplitude = 2|X|/Σw_i.
///
/// Leakage: the Hann window's transform has side lobes of relative height
/// up to 1/(π u (u² − 1)) at u resolutions from its centre (the first one
/// 0.027, −31.5 dB), each a local maximum of |X|. A local maximum no higher
/// than twice that envelope around a stronger peak (or around ω = 0 or the
/// mirror image −ω of a peak) is taken for leakage and dropped; a genuine
/// weak mode that close to a strong one cannot be told from leakage
/// anyway.
///
/// Resolution: the main lobe is 4π/(N dt) = 2 × resolution wide at its
/// zeros, and two modes closer than about 2 × resolution are not resolved
/// (run longer to separate them): depending on their relative phase they
/// make one peak between them or two peaks pushed apart (in antiphase,
/// with extra side peaks at a few % that are not leakage of a Hann
/// lobe). Two equal modes 2 resolutions apart come out as two peaks off by
/// up to about 0.3 resolution, 2.5 or more apart within about 0.03. An
/// isolated peak's ω is far more precise than the resolution (about 1e-5
/// of it for a clean sinusoid), its amplitude to about 1e-6 relative.
///
/// Throws dec::InputError for fewer than 16 samples, a non-finite sample,
/// dt ≤ 0 or non-finite, relative_threshold < 0 or not finite (≥ 1 keeps
/// only the largest peak), or omega_max ≤ 0 or NaN.
ProbeSpectrum probe_spectrum(const std::vector<double>& signal, double dt, double relative_threshold = 1e-3,
                             double omega_max = std::numeric_limits<double>::infinity());

/// The peak of `spectrum` nearest to `omega` (the lower one on a tie), or
/// nothing if it has no peak.
std::optional<SpectralPeak> nearest_peak(const ProbeSpectrum& spectrum, double omega);

// --- Time stepping -------------------------------------------------------

/// The frequency at which the leapfrog (Störmer–Verlet; the Yee scheme's
/// time step) solution of u'' = −ω² u oscillates with time step dt:
///   ω_dt = (2/dt) asin(ω dt / 2)
/// (from sin(ω_dt dt/2) = ω dt/2 for u_n = e^{i ω_dt n dt}; Taflove &
/// Hagness, ch. 4). ω_dt > ω: the time step raises frequencies, by a
/// relative (ω dt)²/24 for small ω dt, against the lattice's lowering.
/// Throws dec::InputError when ω dt/2 > 1: the scheme is unstable for that
/// mode (dt above 2/ω, the CFL limit), and for a negative or non-finite ω
/// or dt ≤ 0 or non-finite. ω dt/2 = 1 exactly is marginal (π/dt).
double leapfrog_frequency(double omega, double dt);

}  // namespace dec::cli::maxwell
