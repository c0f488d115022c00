#include "face_sort.hpp"

#include "count_text.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace dec::detail {
namespace {

// A bucket entry: the packed remaining vertices (the sort key) and the
// occurrence number. `Narrow` fits both into one word when their bits
// allow (every mesh up to ~10^7 vertices for edges, and the triangles of
// meshes of ~10^6 tetrahedra): half the memory, and on these machines
// fresh pages cost more than the sort itself (build notes).
// `b` is the number of occurrence bits, fixed per enumeration.
struct Narrow {
  std::uint64_t word;
  static Narrow make(std::uint64_t key, std::uint32_t o, int b) { return {key << b | o}; }
  std::uint64_t key(int b) const { return word >> b; }
  std::uint32_t occurrence(int b) const { return static_cast<std::uint32_t>(word & ((1ULL << b) - 1)); }
  bool operator<(const Narrow& o) const { return word < o.word; }
};

struct Wide {
  std::uint64_t packed_key;
  std::uint32_t occ;
  static Wide make(std::uint64_t key, std::uint32_t o, int) { return {key, o}; }
  std::uint64_t key(int) const { return packed_key; }
  std::uint32_t occurrence(int) const { return occ; }
  bool operator<(const Wide& o) const { return packed_key < o.packed_key || (packed_key == o.packed_key && occ < o.occ); }
};

int bits_for(std::uint64_t count) {
  int b = 1;
  while (b < 63 && (1ULL << b) < count) ++b;
  return b;
}

template <class E>
void sort_bucket(E* first, E* last) {
  if (last - first <= 16) {  // insertion sort: buckets are small on meshes
    for (E* i = first + 1; i < last; ++i) {
      E e = *i;
      E* j = i;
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
// number is divided. Packs the key when rest·bits ≤ 64; otherwise
// compares tuples (only for k ≥ 3 faces over more than 2^21 vertices).
template <class E, class VertexOf, class Emit>
void bucket_sort_with(std::size_t T, int L, int width, int num_vertices, bool packed, int bits, int ob,
                      VertexOf vertex, Emit emit) {
  const std::size_t num_rows = T * L;
  const int rest = width - 1;
  std::vector<std::uint32_t> start(static_cast<std::size_t>(num_vertices) + 1, 0);
  for (std::size_t t = 0; t < T; ++t)
    for (int j = 0; j < L; ++j) ++start[vertex(t, j, 0) + 1];
  for (int v = 0; v < num_vertices; ++v) start[v + 1] += start[v];

  std::vector<E> entries(num_rows);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    std::uint32_t o = 0;
    for (std::size_t t = 0; t < T; ++t)
      for (int j = 0; j < L; ++j, ++o) {
        std::uint64_t key = 0;
        if (packed)
          for (int i = 1; i <= rest; ++i) key = (key << bits) | static_cast<std::uint64_t>(vertex(t, j, i));
        entries[fill[vertex(t, j, 0)]++] = E::make(key, o, ob);
      }
  }

  auto at = [&](std::uint32_t o, int i) { return vertex(o / L, o % L, i); };
  for (int v = 0; v < num_vertices; ++v) {
    E* first = entries.data() + start[v];
    E* last = entries.data() + start[v + 1];
    if (first == last) continue;
    if (packed) {
      sort_bucket(first, last);
    } else {
      std::sort(first, last, [&](const E& a, const E& b) {
        for (int i = 1; i <= rest; ++i) {
          const int x = at(a.occurrence(ob), i), y = at(b.occurrence(ob), i);
          if (x != y) return x < y;
        }
        return a.occurrence(ob) < b.occurrence(ob);
      });
    }
    for (E* e = first; e < last; ++e) {
      bool same = false;
      if (e != first) {
        if (packed) {
          same = e->key(ob) == (e - 1)->key(ob);
        } else {
          same = true;
          for (int i = 1; i <= rest && same; ++i) same = at(e->occurrence(ob), i) == at((e - 1)->occurrence(ob), i);
        }
      }
      emit(e->occurrence(ob), !same);
    }
  }
}

template <class VertexOf, class Emit>
void bucket_sort(std::size_t T, int L, int width, int num_vertices, VertexOf vertex, Emit emit) {
  const std::size_t num_rows = T * L;
  if (num_rows > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error(with_commas(static_cast<long long>(num_rows)) +
                            " face occurrences, beyond the 4,294,967,295 the face tables number in 32 bits");
  const int bits = bits_for(static_cast<std::uint64_t>(num_vertices));
  const int key_bits = (width - 1) * bits;
  const bool packed = key_bits <= 64;
  const int occurrence_bits = bits_for(num_rows + 1);
  if (packed && key_bits + occurrence_bits <= 64) {
    bucket_sort_with<Narrow>(T, L, width, num_vertices, packed, bits, occurrence_bits, vertex, emit);
  } else {
    bucket_sort_with<Wide>(T, L, width, num_vertices, packed, bits, 0, vertex, emit);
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
      if (face == std::numeric_limits<int>::max() - 1)
        throw std::length_error("more than 2,147,483,647 distinct " + std::to_string(k) +
                                "-faces, beyond what the index type holds");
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
