// Loops spread over the cores: a few std::threads for the length of one loop, no pool kept.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace fapkit {

inline int worker_count() {
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// body(begin, end, worker) over [0, n) on up to `threads` threads (every core by default),
// in `grain`-sized chunks handed out in turn, so that uneven work (a triangular loop, files
// of different sizes) balances; `worker` is in [0, threads) and names the thread's own
// scratch. The calling thread is one of the workers. When a body throws, no chunk starts
// after it, every thread is joined, and the first exception reaches the caller.
inline void parallel_for(int n, const std::function<void(int, int, int)>& body, int grain = 1,
                         int threads = worker_count()) {
  grain = std::max(1, grain);
  threads = std::clamp(threads, 1, std::max(1, (n + grain - 1) / grain));
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&](int worker) {
    try {
      for (int b; (b = next.fetch_add(grain)) < n;) body(b, std::min(n, b + grain), worker);
    } catch (...) {
      next = n;  // no more chunks for anyone
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace fapkit
