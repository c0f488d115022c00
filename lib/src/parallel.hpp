#pragma once
// Loops over top simplices (or faces) split into contiguous ranges, one
// per thread. Callers keep results bit-identical to one thread: each
// output entry is written by one range only, or sums are ordered as the
// serial loop orders them (docs/performance.md, "Threads").

#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace dec::detail {

/// Threads for a loop of `work` items: `requested` if positive (at most
/// one per item), else (0) the hardware's threads, at most one per
/// `min_per_thread` items (a thread costs tens of µs to start; below that
/// the loop runs on the calling thread).
inline int loop_threads(int requested, std::size_t work, std::size_t min_per_thread = 50000) {
  if (requested > 0) return static_cast<int>(std::max<std::size_t>(std::min<std::size_t>(requested, work), 1));
  const int hardware = std::max(static_cast<int>(std::thread::hardware_concurrency()), 1);
  const std::size_t by_work = std::max<std::size_t>(work / std::max<std::size_t>(min_per_thread, 1), 1);
  return static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(hardware), by_work));
}

/// Range p of `parts` equal ranges of [0, n).
inline std::size_t range_begin(std::size_t n, int parts, int p) {
  return n / static_cast<std::size_t>(parts) * static_cast<std::size_t>(p) +
         std::min(n % static_cast<std::size_t>(parts), static_cast<std::size_t>(p));
}

/// Calls body(p, begin, end) for the `parts` ranges of [0, n), range 0 on
/// the calling thread; returns when all are done. An exception from any
/// range is rethrown (the lowest range's, so the same as serially where
/// each range stops at its first failure).
template <class Body>
void parallel_ranges(std::size_t n, int parts, Body&& body) {
  if (parts <= 1) {
    body(0, std::size_t(0), n);
    return;
  }
  std::vector<std::exception_ptr> failure(static_cast<std::size_t>(parts));
  auto run = [&](int p) {
    try {
      body(p, range_begin(n, parts, p), range_begin(n, parts, p + 1));
    } catch (...) {
      failure[static_cast<std::size_t>(p)] = std::current_exception();
    }
  };
  std::vector<std::thread> workers;
  workers.reserve(static_cast<std::size_t>(parts - 1));
  for (int p = 1; p < parts; ++p) workers.emplace_back(run, p);
  run(0);
  for (std::thread& w : workers) w.join();
  for (const std::exception_ptr& e : failure)
    if (e) std::rethrow_exception(e);
}

}  // namespace dec::detail
