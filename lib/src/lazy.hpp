#pragma once
// The library's one lazy-cache idiom (docs/geometry.md, "Compute only what
// a job needs"; in the spirit of geometry-central's require…() quantities,
// one quantity per slot). A quantity lives in a slot
// `std::shared_ptr<const T>`, empty until the first request builds it:
//   - `lazy(mutex, slot, fill)` builds it in place by `fill(T&)` (in place:
//     Eigen 3.4's SparseMatrix has no move constructor, and a copy of a
//     large matrix would double its cost and leave the freed copy resident)
//     under the owner's recursive mutex, so a fill may ask for the owner's
//     other quantities; an exception leaves the slot empty;
//   - once built it is immutable: copies of the owner may share the slot,
//     and a reference to it stays valid as long as one owner holds it;
//   - `built(mutex, slot)` says whether it exists, for the owners' reports
//     of what they computed (a topology-only job can prove it built no
//     circumcentre).

#include <memory>
#include <mutex>

namespace dec::detail {

template <class T, class Fill>
const T& lazy(std::recursive_mutex& mutex, std::shared_ptr<const T>& slot, Fill&& fill) {
  std::lock_guard<std::recursive_mutex> lock(mutex);
  if (!slot) {
    auto built = std::make_shared<T>();
    fill(*built);
    slot = std::move(built);
  }
  return *slot;
}

template <class T>
bool built(std::recursive_mutex& mutex, const std::shared_ptr<const T>& slot) {
  std::lock_guard<std::recursive_mutex> lock(mutex);
  return slot != nullptr;
}

}  // namespace dec::detail
