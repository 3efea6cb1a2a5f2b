// Loops spread over the cores: a few std::threads for the length of one loop, no pool kept.
#pragma once

#include <algorithm>
#include <atomic>
#include <functional>
#include <thread>
#include <vector>

namespace fapkit {

inline int worker_count() {
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// body(begin, end, worker) over [0, n) on up to `threads` threads (every core by default),
// in `grain`-sized chunks handed out in turn, so that uneven work (a triangular loop, files
// of different sizes) balances; `worker` is in [0, threads) and names the thread's own
// scratch. The calling thread is one of the workers.
inline void parallel_for(int n, const std::function<void(int, int, int)>& body, int grain = 1,
                         int threads = worker_count()) {
  grain = std::max(1, grain);
  threads = std::clamp(threads, 1, std::max(1, (n + grain - 1) / grain));
  std::atomic<int> next{0};
  auto work = [&](int worker) {
    for (int b; (b = next.fetch_add(grain)) < n;) body(b, std::min(n, b + grain), worker);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& t : pool) t.join();
}

}  // namespace fapkit
