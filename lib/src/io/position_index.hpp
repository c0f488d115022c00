#pragma once
/// @file io/position_index.hpp (internal)
/// Exactly equal positions → one id each, numbered by first appearance:
/// the exact vertex merge of the STL reader (corners merged while
/// streaming, so 3·10^6 corners are never stored) and of
/// merge_coincident_vertices. An open-addressing hash table of ids on the
/// bits of the coordinates (−0.0 hashed as 0.0, since they compare
/// equal); equal hashes are confirmed by comparing the coordinates, so a
/// collision never merges distinct positions. O(1) per insert.

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

namespace dec::io::detail {

class ExactPositionIndex {
 public:
  explicit ExactPositionIndex(int dimension) : dimension_(static_cast<std::size_t>(dimension)) {}

  /// The id of `position` (`dimension` coordinates): an earlier one's if
  /// equal to it, otherwise the next id, with the position stored.
  int insert(const double* position) {
    if (2 * static_cast<std::size_t>(size() + 1) > table_.size())
      resize_table(std::max<std::size_t>(1024, 2 * table_.size()));
    for (std::size_t slot = hash(position) & mask_;; slot = (slot + 1) & mask_) {
      const int id = table_[slot];
      if (id < 0) {
        table_[slot] = size();
        positions_.insert(positions_.end(), position, position + dimension_);
        return table_[slot];
      }
      if (std::equal(position, position + dimension_, &positions_[dimension_ * static_cast<std::size_t>(id)]))
        return id;
    }
  }

  /// Number of distinct positions so far.
  int size() const { return dimension_ == 0 ? 0 : static_cast<int>(positions_.size() / dimension_); }

  /// The distinct positions by id, `dimension` coordinates each, as first
  /// inserted.
  const std::vector<double>& positions() const { return positions_; }
  std::vector<double>& positions() { return positions_; }

  /// Frees the hash table: no insert() after it (the STL reader's
  /// positions outlive it, and the table is a third of their size).
  void release_table() {
    table_ = {};
    mask_ = 0;
  }

  /// Room for up to `inserts` positions (address space only until used),
  /// and a table for `expected` distinct ones, which grows if there are more.
  void reserve(std::size_t inserts, std::size_t expected) {
    positions_.reserve(dimension_ * inserts);
    std::size_t slots = 1024;
    while (slots < 2 * expected) slots *= 2;
    if (slots > table_.size()) resize_table(slots);
  }

 private:
  static std::uint64_t bits(double value) {
    if (value == 0) value = 0;  // −0.0 and 0.0 are one position
    std::uint64_t b;
    std::memcpy(&b, &value, sizeof b);
    return b;
  }
  static std::uint64_t mix(std::uint64_t h) {  // MurmurHash3's 64-bit finalizer
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdULL;
    h ^= h >> 33;
    h *= 0xc4ceb9fe1a85ec53ULL;
    return h ^ (h >> 33);
  }
  std::uint64_t hash(const double* p) const {
    std::uint64_t h = 0;
    for (std::size_t c = dimension_; c-- > 0;) h = mix(bits(p[c]) ^ h);
    return h;
  }

  void resize_table(std::size_t slots) {
    table_.assign(slots, -1);
    mask_ = slots - 1;
    for (int id = 0; id < size(); ++id) {
      std::size_t slot = hash(&positions_[dimension_ * static_cast<std::size_t>(id)]) & mask_;
      while (table_[slot] >= 0) slot = (slot + 1) & mask_;
      table_[slot] = id;
    }
  }

  std::size_t dimension_;
  std::vector<double> positions_;  // dimension_ per id
  std::vector<int> table_;         // ids, −1 for an empty slot; a power of two, at most half full
  std::size_t mask_ = 0;
};

}  // namespace dec::io::detail
