// Internal: a tiny deterministic parallel-for over std::thread. Work item i always computes the
// same thing whatever thread runs it; callers store results by index, so the outcome does not
// depend on the thread count.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "continuum/common/error.hpp"

namespace continuum {
namespace detail {

/// Threads to use: @p threads > 0 as given, 0 = all hardware threads; negative is an InputError.
inline int resolveThreads(int threads) {
  if (threads < 0) {
    throw InputError("threads must be >= 0 (0 = all cores), got " + std::to_string(threads));
  }
  if (threads > 0) return threads;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

/// Like parallelFor, but calls fn(i, worker) with the worker's number in [0, threads), so that
/// a worker can reuse its own scratch.
template <class F>
void parallelForWorker(std::size_t count, int threads, F&& fn, std::size_t chunk = 1) {
  if (count == 0) return;
  chunk = std::max<std::size_t>(chunk, 1);
  const std::size_t chunks = (count + chunk - 1) / chunk;
  const int workers = static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(resolveThreads(threads)), chunks));
  if (workers <= 1) {
    for (std::size_t i = 0; i < count; ++i) fn(i, 0);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&](int worker) {
    for (;;) {
      const std::size_t c = next.fetch_add(1);
      if (c >= chunks) return;
      try {
        const std::size_t end = std::min(count, (c + 1) * chunk);
        for (std::size_t i = c * chunk; i < end; ++i) fn(i, worker);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next.store(chunks);
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(workers - 1));
  for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
  work(0);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

/// Calls fn(i) for i in [0, count) on up to @p threads threads (resolved), handing out chunks
/// of @p chunk consecutive items. The first exception thrown by any item is rethrown.
template <class F>
void parallelFor(std::size_t count, int threads, F&& fn, std::size_t chunk = 1) {
  parallelForWorker(
      count, threads, [&fn](std::size_t i, int) { fn(i); }, chunk);
}

}  // namespace detail
}  // namespace continuum
