#pragma once
// Fresh memory is slow on the machines we measure on: the first touch of
// a 4 KiB page costs ~12–16 µs (build notes; a new 100 MB buffer takes
// ~0.3–0.4 s to fill), while a 2 MiB transparent huge page costs one fault
// (the same 100 MB in ~10 ms). On a 10^6-tetrahedron box the face tables,
// sort buffers and per-simplex vectors are ~0.5 GB of fresh memory, more
// time than the arithmetic. So the large buffers of the complex and the
// geometry are advised as huge-page candidates right after allocation,
// before their first touch. Where transparent huge pages are disabled
// ("never") or unavailable (not Linux) this does nothing; where they are
// "always" it changes nothing either. Only whole 2 MiB blocks inside the
// buffer are advised, so no other allocation shares the advice.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace dec::detail {

/// Advises the 2 MiB-aligned blocks inside [data, data + bytes) for
/// transparent huge pages (a hint: failures are ignored).
inline void advise_huge_pages(const void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t huge = std::uintptr_t(1) << 21;
  if (bytes < 2 * huge) return;  // small buffers: not worth a system call
  const auto first = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t begin = (first + huge - 1) & ~(huge - 1);
  const std::uintptr_t end = (first + bytes) & ~(huge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

/// Allocator for large buffers that are filled once and read many times:
/// blocks of at least 4 MiB are 2 MiB-aligned and rounded up to whole
/// 2 MiB pages (no 4 KiB faults at either end) and advised; elements are
/// default-initialised, so `resize` does not zero what the caller is
/// about to overwrite (ints and doubles are left indeterminate).
template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t huge = std::size_t(1) << 21;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}
  T* allocate(std::size_t count) {
    const std::size_t bytes = count * sizeof(T);
    if (bytes < 2 * huge) return std::allocator<T>().allocate(count);
    void* p = ::operator new(rounded(bytes), std::align_val_t(huge));
    advise_huge_pages(p, rounded(bytes));
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t count) {
    const std::size_t bytes = count * sizeof(T);
    if (bytes < 2 * huge) return std::allocator<T>().deallocate(p, count);
    ::operator delete(p, rounded(bytes), std::align_val_t(huge));
  }
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible<U>::value) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const HugePageAllocator<U>&) const { return false; }

 private:
  static std::size_t rounded(std::size_t bytes) { return (bytes + huge - 1) / huge * huge; }
};

template <class T>
using HugePageVector = std::vector<T, HugePageAllocator<T>>;

/// Gives `v` (a std::vector) room for `count` elements, advised, before
/// it is resized and so first touched.
template <class Vector>
void reserve_huge_pages(Vector& v, std::size_t count) {
  v.reserve(count);
  advise_huge_pages(v.data(), v.capacity() * sizeof(typename Vector::value_type));
}

}  // namespace dec::detail
