#pragma once
// Helpers shared by the test suites.

#include <dec/complex.hpp>
#include <dec/error.hpp>
#include <dec/geometry.hpp>
#include <dec/mesh.hpp>

#include "file_support.hpp"

#include <Eigen/LU>

#include <gtest/gtest.h>

#include <sys/resource.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <functional>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace dec::test {

/// A mesh with its complex and geometry (the geometry refers to the
/// complex: never moved or copied).
struct Scene {
  explicit Scene(const Mesh& mesh) : complex(mesh.complex()), geometry(complex) {}
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;
  int dimension() const { return complex.dimension(); }
  SimplicialComplex complex;
  Geometry geometry;
};

/// Runs `f`, expects an InputError whose message contains every fragment.
inline void expect_input_error(const std::function<void()>& f, const std::vector<std::string>& fragments) {
  try {
    f();
    ADD_FAILURE() << "expected dec::InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (const auto& frag : fragments)
      EXPECT_NE(what.find(frag), std::string::npos) << "message '" << what << "' lacks '" << frag << "'";
  }
}

/// Runs `f` with the address space limited to what the process has plus
/// `extra` bytes, so that a regression of a refusal "before allocating"
/// fails (std::bad_alloc) instead of growing to gigabytes on a shared
/// machine. Not under ASan, which reserves terabytes of address space.
#if defined(__SANITIZE_ADDRESS__)
#define DEC_TEST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DEC_TEST_UNDER_ASAN 1
#endif
#endif
inline void with_address_space_limit(std::size_t extra, const std::function<void()>& f) {
#if defined(DEC_TEST_UNDER_ASAN)
  (void)extra;
  f();
#else
  long pages = 0;
  std::ifstream("/proc/self/statm") >> pages;
  rlimit old{};
  getrlimit(RLIMIT_AS, &old);
  rlimit limited = old;
  limited.rlim_cur = static_cast<rlim_t>(pages) * 4096 + extra;
  if (old.rlim_cur != RLIM_INFINITY && old.rlim_cur < limited.rlim_cur) limited.rlim_cur = old.rlim_cur;
  setrlimit(RLIMIT_AS, &limited);
  try {
    f();
  } catch (...) {
    setrlimit(RLIMIT_AS, &old);
    throw;
  }
  setrlimit(RLIMIT_AS, &old);
#endif
}

/// A random pure complex: `count` distinct random n-simplices on
/// `vertices` vertices, in random vertex order.
inline Eigen::MatrixXi random_simplices(int n, int vertices, int count, std::mt19937& rng) {
  long long possible = 1;
  for (int i = 1; i <= n + 1; ++i) possible = possible * (vertices - n - 1 + i) / i;
  if (count > possible) throw std::invalid_argument("random_simplices: more simplices than subsets");
  std::set<std::vector<int>> seen;
  Eigen::MatrixXi rows(count, n + 1);
  std::vector<int> all(vertices);
  for (int i = 0; i < vertices; ++i) all[i] = i;
  int r = 0;
  while (r < count) {
    std::shuffle(all.begin(), all.end(), rng);
    std::vector<int> s(all.begin(), all.begin() + n + 1), key = s;
    std::sort(key.begin(), key.end());
    if (!seen.insert(key).second) continue;
    for (int i = 0; i <= n; ++i) rows(r, i) = s[i];
    ++r;
  }
  return rows;
}

/// Every stored value of a sparse matrix is exactly zero.
template <class M>
bool exactly_zero(const M& m) {
  for (int k = 0; k < m.outerSize(); ++k)
    for (typename M::InnerIterator it(m, k); it; ++it)
      if (it.value() != 0.0) return false;
  return true;
}

/// d! times the signed volume of top simplex t of a d-mesh in R^d (the
/// determinant of its edge vectors from the first vertex).
inline double signed_volume_times_factorial(const Mesh& m, Index t) {
  const int d = m.dimension();
  Eigen::MatrixXd e(d, d);
  for (int i = 0; i < d; ++i) e.row(i) = m.vertices.row(m.simplices(t, i + 1)) - m.vertices.row(m.simplices(t, 0));
  return e.determinant();
}

/// Bit-level equality: distinguishes -0.0 from 0.0 and is what "exact
/// round trip" means.
inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Positions equal bit for bit (the first difference is reported).
inline void expect_same_positions(const PositionMatrix& a, const PositionMatrix& b) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      ASSERT_TRUE(same_bits(a(i, j), b(i, j)))
          << "vertex " << i << " coordinate " << j << ": " << a(i, j) << " vs " << b(i, j);
    }
  }
}

/// Passes when `action` throws FileError whose message contains every one
/// of `parts`; shows the message otherwise (and on success).
inline ::testing::AssertionResult throws_file_error(const std::function<void()>& action,
                                                    const std::vector<std::string>& parts) {
  try {
    action();
  } catch (const FileError& e) {
    const std::string message = e.what();
    for (const std::string& part : parts) {
      if (message.find(part) == std::string::npos) {
        return ::testing::AssertionFailure() << "message \"" << message << "\" lacks \"" << part << "\"";
      }
    }
    return ::testing::AssertionSuccess() << message;
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw another exception: " << e.what();
  }
  return ::testing::AssertionFailure() << "did not throw";
}

// The mesh with its interior vertices moved by up to `fraction` × `spacing`
// in each coordinate (seeded): obtuse simplices, circumcentres outside,
// negative stars and shares; the boundary stays.
inline Mesh jittered(Mesh m, double spacing, unsigned seed, double fraction = 0.3) {
  const SimplicialComplex K = m.complex();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-fraction * spacing, fraction * spacing);
  for (Index v = 0; v < K.num_vertices(); ++v)
    if (!K.on_boundary(0)[v])
      for (Index c = 0; c < m.vertices.cols(); ++c) m.vertices(K.input_vertex()[v], c) += u(rng);
  return m;
}

// A random k-cochain, entries uniform in [−1, 1] (seeded).
inline Eigen::VectorXd random_cochain(const SimplicialComplex& K, int k, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd x(K.num_simplices(k));
  for (Index i = 0; i < x.size(); ++i) x[i] = u(rng);
  return x;
}

// The mesh with its vertex rows reversed: every simplex's ascending order
// changes, so the reference orientations of many simplices flip. `move`
// carries a k-cochain of the original complex to this one with the
// signs of the reorientation; an operator independent of the vertex
// numbering commutes with it.
struct Reversed {
  explicit Reversed(const Mesh& m) : mesh(reverse(m)), V(m.vertices.rows()), complex(mesh.complex()) {}
  static Mesh reverse(const Mesh& m) {
    Mesh r = m;
    const Index V = m.vertices.rows();
    for (Index v = 0; v < V; ++v) r.vertices.row(V - 1 - v) = m.vertices.row(v);
    r.simplices = (V - 1) - m.simplices.array();
    return r;
  }
  Eigen::VectorXd move(const SimplicialComplex& K, int k, const Eigen::VectorXd& x) const {
    Eigen::VectorXd y(x.size());
    const IndexMatrixView s = K.simplices(k);
    for (Index i = 0; i < s.rows(); ++i) {
      std::vector<int> in_r;
      for (int j = 0; j <= k; ++j)
        in_r.push_back(static_cast<int>(complex.vertex_of_input()[V - 1 - K.input_vertex()[s(i, j)]]));
      const Index id = complex.find_simplex(in_r);
      EXPECT_GE(id, 0);
      // The order of in_r (K's ascending order) against the ascending one here.
      int sign = 1;
      for (std::size_t p = 0; p < in_r.size(); ++p)
        for (std::size_t q = p + 1; q < in_r.size(); ++q)
          if (in_r[p] > in_r[q]) sign = -sign;
      y[id] = sign * x[i];
    }
    return y;
  }
  Mesh mesh;
  Index V;
  SimplicialComplex complex;
};

}  // namespace dec::test
