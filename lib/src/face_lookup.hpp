#pragma once
// Face tables of a pure complex by sorted keys and lookup (the fast path
// of SimplicialComplex::faces; detail::enumerate_faces in face_sort.hpp
// stays the general one, for keys that do not fit in a word).
//
// Each local k-face of a top simplex ("occurrence") has a first vertex v
// and a key: its other k vertices packed into one word. Keys are bucketed
// by v with a counting sort, each bucket (a few dozen keys on a mesh) is
// sorted and made unique: the distinct faces in lexicographic order of
// their sorted vertex tuples, bucket by bucket, written as the face rows.
// Then each occurrence finds its face among its bucket's rows (by counting
// the smaller ones), walking the top simplices in order, so the top-face
// table is written sequentially. Against sorting (key, occurrence) pairs
// and scattering the ids: half the sort buffer for edges (32-bit keys) and
// no random writes. The key buffer is freed before the top-face table is
// allocated, so the table can take its memory, and all large buffers are
// advised as huge pages (huge_pages.hpp): on the machines we measure on,
// first-touching fresh memory costs more than the sort. Counting,
// emission, bucket sorts and lookups run in ranges on several threads
// (parallel.hpp), with the same tables as one.

#include "count_text.hpp"
#include "huge_pages.hpp"
#include "local_faces.hpp"
#include "parallel.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace dec::detail {

/// Bits per vertex id in a packed key: ids in [0, V).
inline int vertex_bits(std::uint64_t num_vertices) {
  int b = 1;
  while (b < 63 && (1ULL << b) < num_vertices) ++b;
  return b;
}

/// The distinct keys of bucket v: keys[start .. start + size), sorted;
/// their ids base + position.
struct Bucket {
  std::uint32_t start = 0, size = 0, base = 0;
};

template <class Key>
struct SortedBuckets {
  HugePageVector<Key> keys;
  std::vector<Bucket> buckets;  // #V
  std::size_t count = 0;        // distinct keys in all
  bool duplicates = false;      // some bucket held a key twice
};

/// Buckets `rows` keys by first vertex, each bucket sorted and made
/// unique. The keys come from `items` (top simplices) in ranges:
/// `count(begin, end, add)` calls add(v, m) to count m rows with first
/// vertex v among items [begin, end) (in bulk where it can);
/// `each(begin, end, emit)` calls emit(v, key) for each of their rows.
/// With `threads` (loop_threads) the item ranges run in parallel: each
/// range counts its rows per bucket, so it knows where its rows go inside
/// each bucket (after those of the ranges before it), and every bucket
/// holds its keys in item order, as one thread would put them.
template <class Key, class Count, class Each>
SortedBuckets<Key> sort_buckets(std::size_t rows, int num_vertices, std::size_t items, int threads, Count count,
                                Each each) {
  if (rows > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error(with_commas(static_cast<long long>(rows)) +
                            " face occurrences, beyond the 4,294,967,295 the face tables number in 32 bits");
  SortedBuckets<Key> b;
  const std::size_t V = static_cast<std::size_t>(num_vertices);
  const int parts = loop_threads(threads, items);
  // cursor[p][v]: rows of range p in bucket v, then where range p writes
  // its next row of bucket v.
  std::vector<std::vector<std::uint32_t>> cursor(static_cast<std::size_t>(parts), std::vector<std::uint32_t>(V));
  parallel_ranges(items, parts, [&](int p, std::size_t begin, std::size_t end) {
    std::uint32_t* c = cursor[static_cast<std::size_t>(p)].data();
    count(begin, end, [c](int v, std::uint32_t m) { c[v] += m; });
  });
  b.buckets.resize(V);
  std::uint32_t start = 0;
  for (std::size_t v = 0; v < V; ++v) {
    b.buckets[v].start = start;
    for (std::vector<std::uint32_t>& c : cursor) {
      const std::uint32_t m = c[v];
      c[v] = start;
      start += m;
    }
    b.buckets[v].size = start - b.buckets[v].start;
  }
  b.keys.resize(rows);
  parallel_ranges(items, parts, [&](int p, std::size_t begin, std::size_t end) {
    std::uint32_t* c = cursor[static_cast<std::size_t>(p)].data();
    Key* keys = b.keys.data();
    each(begin, end, [c, keys](int v, Key key) { keys[c[v]++] = key; });
  });
  cursor.clear();
  // Each bucket sorted and made unique, bucket ranges in parallel; then
  // the ids, numbered bucket by bucket.
  const int bucket_parts = loop_threads(threads, rows);
  std::vector<char> duplicates(static_cast<std::size_t>(bucket_parts), 0);
  parallel_ranges(V, bucket_parts, [&](int p, std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      Bucket& bucket = b.buckets[v];
      Key* first = b.keys.data() + bucket.start;
      Key* last = first + bucket.size;
      std::sort(first, last);
      Key* unique_end = std::unique(first, last);
      if (unique_end != last) duplicates[static_cast<std::size_t>(p)] = 1;
      bucket.size = static_cast<std::uint32_t>(unique_end - first);
    }
  });
  std::size_t next = 0;
  for (Bucket& bucket : b.buckets) {
    bucket.base = static_cast<std::uint32_t>(next);
    next += bucket.size;
  }
  b.count = next;
  b.duplicates = std::find(duplicates.begin(), duplicates.end(), 1) != duplicates.end();
  return b;
}

/// Whether rows of `width` ascending ids in [0, V) pack their ids after
/// the first into a key of at most `key_bits` bits.
inline bool keys_fit(int width, int num_vertices, int key_bits) {
  return (width - 1) * vertex_bits(static_cast<std::uint64_t>(num_vertices)) <= key_bits;
}

/// Whether two of the rows (#R × width, each ascending, ids in [0, V))
/// are equal. Needs keys_fit(width, V, 64).
inline bool has_duplicate_rows(const std::vector<int>& rows, int width, int num_vertices, int threads) {
  const int bits = vertex_bits(static_cast<std::uint64_t>(num_vertices));
  const std::size_t R = rows.size() / width;
  auto run = [&](auto zero_key) {
    using Key = decltype(zero_key);
    return sort_buckets<Key>(
               R, num_vertices, R, threads,
               [&](std::size_t begin, std::size_t end, auto add) {
                 for (std::size_t r = begin; r < end; ++r) add(rows[r * width], 1);
               },
               [&](std::size_t begin, std::size_t end, auto emit) {
                 for (std::size_t r = begin; r < end; ++r) {
                   Key key = 0;
                   for (int i = 1; i < width; ++i) key = static_cast<Key>(key << bits) | static_cast<Key>(rows[r * width + i]);
                   emit(rows[r * width], key);
                 }
               })
        .duplicates;
  };
  return keys_fit(width, num_vertices, 32) ? run(std::uint32_t(0)) : run(std::uint64_t(0));
}

/// The k-face tables (1 ≤ k < n) of the top simplices `top` (#T rows of
/// n+1 ascending ids in [0, V)), numbered lexicographically: `simplices`
/// (#F × (k+1)) and `top_faces` (#T × C(n+1, k+1)). False, leaving both
/// untouched, when the other k vertices do not pack into 64 bits. The
/// loops over top simplices and over buckets run on up to `threads`
/// (loop_threads); the tables are the same for any count.
inline bool enumerate_faces_by_lookup(const std::vector<int>& top, int n, int num_vertices,
                                      const LocalFaces& local, int k, HugePageVector<int>& simplices,
                                      HugePageVector<int>& top_faces, int& count, int threads) {
  if (!keys_fit(k + 1, num_vertices, 64)) return false;
  const int bits = vertex_bits(static_cast<std::uint64_t>(num_vertices));
  const std::size_t T = top.size() / (n + 1);
  const int L = local.count(k);
  const int* pos = local.positions(k, 0);  // L × (k+1), contiguous
  // K: k where it is known when compiling (edges and triangles), else 0;
  // the lookups' inner loops then unroll.
  auto run = [&](auto zero_key, auto fixed_k) {
    using Key = decltype(zero_key);
    constexpr int K = decltype(fixed_k)::value;
    const int kk = K > 0 ? K : k;
    auto key = [&](const int* row, const int* p) {
      Key key = 0;
      for (int i = 1; i <= kk; ++i) key = static_cast<Key>(key << bits) | static_cast<Key>(row[p[i]]);
      return key;
    };
    // Local faces whose first position is p: C(n − p, k) of them.
    std::vector<std::uint32_t> starting_at(n + 1);
    for (int p = 0; p + k <= n; ++p) starting_at[p] = static_cast<std::uint32_t>(binomial(n - p, k));
    SortedBuckets<Key> b = sort_buckets<Key>(
        T * L, num_vertices, T, threads,
        [&](std::size_t begin, std::size_t end, auto add) {
          for (std::size_t t = begin; t < end; ++t)
            for (int p = 0; p + k <= n; ++p) add(top[t * (n + 1) + p], starting_at[p]);
        },
        [&](std::size_t begin, std::size_t end, auto emit) {
          for (std::size_t t = begin; t < end; ++t) {
            const int* row = &top[t * (n + 1)];
            for (int j = 0; j < L; ++j) emit(row[pos[j * (k + 1)]], key(row, pos + j * (k + 1)));
          }
        });
    if (b.count > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      throw std::length_error(with_commas(static_cast<long long>(b.count)) + " distinct " + std::to_string(k) +
                              "-faces, beyond the 2,147,483,647 the index type holds");
    count = static_cast<int>(b.count);
    simplices.resize(b.count * (k + 1));
    const Key mask = static_cast<Key>((Key(1) << bits) - 1);
    // Each bucket's faces go to rows base.. of its own: bucket ranges in
    // parallel.
    parallel_ranges(static_cast<std::size_t>(num_vertices), loop_threads(threads, b.count),
                    [&](int, std::size_t begin, std::size_t end) {
                      for (std::size_t v = begin; v < end; ++v) {
                        const Bucket& bucket = b.buckets[v];
                        int* at = simplices.data() + static_cast<std::size_t>(bucket.base) * (k + 1);
                        for (std::uint32_t i = 0; i < bucket.size; ++i, at += k + 1) {
                          const Key key = b.keys[bucket.start + i];
                          at[0] = static_cast<int>(v);
                          for (int m = 0; m < k; ++m) at[k - m] = static_cast<int>((key >> (m * bits)) & mask);
                        }
                      }
                    });
    // The face rows hold the distinct keys in the same order, packed: the
    // lookups read them there, and the keys are freed before the top-face
    // table is allocated, which can take their memory (fresh memory costs
    // more than the sort; huge_pages.hpp).
    HugePageVector<Key>().swap(b.keys);
    // Whether face f precedes the face with other vertices `other` (k of
    // them, ascending) in its bucket.
    auto precedes = [&](std::size_t f, const int* other) {
      const int* row = simplices.data() + f * (kk + 1) + 1;
      if (K == 1) return row[0] < other[0];
      if (K == 2) return row[0] < other[0] || (row[0] == other[0] && row[1] < other[1]);
      return std::lexicographical_compare(row, row + kk, other, other + kk);
    };
    // The id of the face with first vertex v and other vertices `other`
    // (present).
    auto find = [&](int v, const int* other) {
      const Bucket& bucket = b.buckets[static_cast<std::size_t>(v)];
      std::size_t first = bucket.base, size = bucket.size;
      if (size > 32) {  // binary search
        while (size > 0) {
          const std::size_t half = size / 2;
          if (precedes(first + half, other)) {
            first += half + 1;
            size -= half + 1;
          } else {
            size = half;
          }
        }
        return static_cast<int>(first);
      }
      // Small buckets (all of them on meshes): count the preceding faces,
      // without the mispredicted branches of a binary search.
      std::size_t below = 0;
      for (std::size_t i = 0; i < size; ++i) below += precedes(first + i, other);
      return static_cast<int>(first + below);
    };
    top_faces.resize(T * L);
    parallel_ranges(T, loop_threads(threads, T), [&](int, std::size_t begin, std::size_t end) {
      for (std::size_t t = begin; t < end; ++t) {
        const int* row = &top[t * (n + 1)];
        for (int j = 0; j < L; ++j) {
          const int* p = pos + j * (kk + 1);
          std::array<int, 20> other;  // k < n ≤ 20
          for (int i = 0; i < kk; ++i) other[i] = row[p[i + 1]];
          top_faces[t * L + j] = find(row[p[0]], other.data());
        }
      }
    });
  };
  auto with_key = [&](auto zero_key) {
    if (k == 1) {
      run(zero_key, std::integral_constant<int, 1>());
    } else if (k == 2) {
      run(zero_key, std::integral_constant<int, 2>());
    } else {
      run(zero_key, std::integral_constant<int, 0>());
    }
  };
  if (keys_fit(k + 1, num_vertices, 32)) {
    with_key(std::uint32_t(0));
  } else {
    with_key(std::uint64_t(0));
  }
  return true;
}

}  // namespace dec::detail
