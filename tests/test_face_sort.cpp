// The face-enumeration sort (lib/src/face_sort.hpp): each of its three
// key layouts (one packed word, packed key + occurrence, tuple compare)
// gives the lexicographic order with ties in index order.

#include "face_sort.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace {

// Random sorted rows of `width` distinct ids in [0, V), with duplicates.
std::vector<int> random_rows(int count, int width, int V, std::mt19937& rng) {
  std::uniform_int_distribution<int> u(0, V - 1);
  std::vector<int> rows;
  for (int r = 0; r < count; ++r) {
    if (r > 0 && r % 7 == 0) {  // a duplicate of an earlier row
      const int src = u(rng) % r;
      rows.insert(rows.end(), rows.begin() + src * width, rows.begin() + (src + 1) * width);
      continue;
    }
    std::vector<int> s;
    while (static_cast<int>(s.size()) < width) {
      const int v = u(rng);
      if (std::find(s.begin(), s.end(), v) == s.end()) s.push_back(v);
    }
    std::sort(s.begin(), s.end());
    rows.insert(rows.end(), s.begin(), s.end());
  }
  return rows;
}

void expect_lexicographic(int count, int width, int V) {
  std::mt19937 rng(static_cast<unsigned>(count * 31 + width * 7 + V));
  const std::vector<int> rows = random_rows(count, width, V, rng);
  std::vector<int> expected(count);
  std::iota(expected.begin(), expected.end(), 0);
  std::stable_sort(expected.begin(), expected.end(), [&](int a, int b) {
    return std::lexicographical_compare(rows.begin() + a * width, rows.begin() + (a + 1) * width,
                                        rows.begin() + b * width, rows.begin() + (b + 1) * width);
  });
  EXPECT_EQ(dec::detail::lexicographic_order(rows, width, V), expected) << "width " << width << ", V " << V;
}

}  // namespace

TEST(FaceSort, OneWordKeysSortLexicographically) { expect_lexicographic(5000, 3, 1000); }

TEST(FaceSort, WideKeysSortLexicographically) {
  // 3 × 20 key bits + 13 occurrence bits > 64.
  expect_lexicographic(5000, 4, 1 << 20);
}

TEST(FaceSort, UnpackableKeysSortLexicographically) {
  // 3 × 22 key bits > 64: tuples are compared.
  expect_lexicographic(5000, 4, 1 << 22);
}

TEST(FaceSort, EnumerationNumbersEachFaceOnce) {
  // Two triangles sharing an edge: 5 distinct edges, the shared one in both.
  const std::vector<int> top = {0, 1, 2, 1, 2, 3};
  const dec::detail::LocalFaces local(2);
  const auto e = dec::detail::enumerate_faces(top, 2, 4, local, 1);
  EXPECT_EQ(e.count, 5);
  EXPECT_EQ(e.simplices, (std::vector<int>{0, 1, 0, 2, 1, 2, 1, 3, 2, 3}));
  // Local edges of [a b c] in lexicographic order: ab, ac, bc.
  EXPECT_EQ(e.top_faces, (std::vector<int>{0, 1, 2, 2, 3, 4}));
}
