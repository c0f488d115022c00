#include "face_sort.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace dec::detail {
namespace {

struct Entry {
  std::uint64_t key;  // remaining vertices, packed
  std::uint32_t occurrence;
  bool operator<(const Entry& o) const {
    return key < o.key || (key == o.key && occurrence < o.occurrence);
  }
};

int bits_for(int num_vertices) {
  int b = 1;
  while (b < 31 && (1LL << b) < num_vertices) ++b;
  return b;
}

void sort_bucket(Entry* first, Entry* last) {
  if (last - first <= 16) {  // insertion sort: buckets are small on meshes
    for (Entry* i = first + 1; i < last; ++i) {
      Entry e = *i;
      Entry* j = i;
      for (; j > first && e < *(j - 1); --j) *j = *(j - 1);
      *j = e;
    }
  } else {
    std::sort(first, last);
  }
}

// The generic sort over rows o = t·L + j: buckets by first vertex, then
// by a key of the remaining `rest` vertices. `vertex(t, j, i)` gives the
// i-th vertex of row (t, j); the loops run over t and j so that no row
// number is ever divided. Packs the key when rest·bits ≤ 64; otherwise
// compares tuples (only for k ≥ 3 faces over more than 2^21 vertices).
template <class VertexOf, class Emit>
void bucket_sort(std::size_t T, int L, int width, int num_vertices, VertexOf vertex, Emit emit) {
  const std::size_t num_rows = T * L;
  if (num_rows > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("face enumeration: more than 2^32 face occurrences");
  const int rest = width - 1;
  const int bits = bits_for(num_vertices);
  const bool packed = rest * bits <= 64;

  std::vector<std::uint32_t> start(static_cast<std::size_t>(num_vertices) + 1, 0);
  for (std::size_t t = 0; t < T; ++t)
    for (int j = 0; j < L; ++j) ++start[vertex(t, j, 0) + 1];
  for (int v = 0; v < num_vertices; ++v) start[v + 1] += start[v];

  std::vector<Entry> entries(num_rows);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    std::uint32_t o = 0;
    for (std::size_t t = 0; t < T; ++t)
      for (int j = 0; j < L; ++j, ++o) {
        std::uint64_t key = 0;
        if (packed)
          for (int i = 1; i <= rest; ++i)
            key = (key << bits) | static_cast<std::uint64_t>(vertex(t, j, i));
        entries[fill[vertex(t, j, 0)]++] = Entry{key, o};
      }
  }

  auto at = [&](std::uint32_t o, int i) { return vertex(o / L, o % L, i); };
  for (int v = 0; v < num_vertices; ++v) {
    Entry* first = entries.data() + start[v];
    Entry* last = entries.data() + start[v + 1];
    if (first == last) continue;
    if (packed) {
      sort_bucket(first, last);
    } else {
      std::sort(first, last, [&](const Entry& a, const Entry& b) {
        for (int i = 1; i <= rest; ++i) {
          const int x = at(a.occurrence, i), y = at(b.occurrence, i);
          if (x != y) return x < y;
        }
        return a.occurrence < b.occurrence;
      });
    }
    for (Entry* e = first; e < last; ++e) {
      bool same = false;
      if (e != first) {
        if (packed) {
          same = e->key == (e - 1)->key;
        } else {
          same = true;
          for (int i = 1; i <= rest && same; ++i) same = at(e->occurrence, i) == at((e - 1)->occurrence, i);
        }
      }
      emit(e->occurrence, !same);
    }
  }
}

}  // namespace

FaceEnumeration enumerate_faces(const std::vector<int>& top, int n, int num_vertices,
                                const LocalFaces& local, int k) {
  const int L = local.count(k);
  const std::size_t T = top.size() / (n + 1);
  const int* pos = local.positions(k, 0);  // L × (k+1), contiguous
  auto vertex = [&](std::size_t t, int j, int i) { return top[t * (n + 1) + pos[j * (k + 1) + i]]; };

  FaceEnumeration out;
  out.top_faces.resize(T * L);
  // Upper bound; untouched capacity costs address space, not memory.
  out.simplices.reserve(T * L * (k + 1));
  int face = -1;
  bucket_sort(T, L, k + 1, num_vertices, vertex, [&](std::uint32_t o, bool is_new) {
    if (is_new) {
      ++face;
      const std::size_t t = o / L;
      const int j = static_cast<int>(o % L);
      for (int i = 0; i <= k; ++i) out.simplices.push_back(vertex(t, j, i));
    }
    out.top_faces[o] = face;
  });
  out.count = face + 1;
  return out;
}

std::vector<int> lexicographic_order(const std::vector<int>& rows, int width, int num_vertices) {
  std::vector<int> order;
  order.reserve(rows.size() / width);
  bucket_sort(
      rows.size() / width, 1, width, num_vertices,
      [&](std::size_t o, int, int i) { return rows[o * width + i]; },
      [&](std::uint32_t o, bool) { order.push_back(static_cast<int>(o)); });
  return order;
}

}  // namespace dec::detail
