#pragma once
/// @file parallel.hpp
/// A minimal parallel loop for independent runs (validation flights, Monte
/// Carlo samples). Results go to per-index slots, so the outcome does not
/// depend on the thread count.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace strapdown {

/// Reports progress: (done, total). Called from the calling thread.
using Progress = std::function<void(std::size_t, std::size_t)>;

/// Threads to use when the caller says 0: the hardware's, at least 1.
inline unsigned default_threads() { return std::max(1u, std::thread::hardware_concurrency()); }

/// Runs body(i) for i in [0, n) on `threads` threads (0: default_threads()).
/// The first exception thrown by a body is rethrown here after all threads
/// stop. `progress`, if set, is called about every 0.2 s and once at the end.
template <typename Body>
void parallel_for(std::size_t n, unsigned threads, Body&& body, const Progress& progress = {}) {
  if (threads == 0) threads = default_threads();
  threads = unsigned(std::min<std::size_t>(threads, std::max<std::size_t>(n, 1)));
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto worker = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) {
      try {
        body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
        next = n;  // stop handing out work
      }
      done.fetch_add(1);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < threads; ++k) pool.emplace_back(worker);
  if (progress) {
    // The calling thread reports while the pool works, and joins in at the end.
    pool.emplace_back(worker);
    for (;;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      const std::size_t d = done.load();
      if (d >= n || failed.load()) break;
      progress(d, n);
    }
  } else {
    worker();
  }
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  if (progress) progress(n, n);  // exactly once with done == total
}

}  // namespace strapdown
