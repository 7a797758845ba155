#include "axo/ident/run/worker_pool.hpp"

#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/partitioner.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <map>
#include <memory>
#include <mutex>

namespace axo::ident {

namespace {

/// One arena per thread count asked for, created on first use and kept: its workers come from
/// oneTBB's process-wide pool, which persists between calls.
tbb::task_arena& arena(int threads) {
  static std::mutex mutex;
  static std::map<int, std::unique_ptr<tbb::task_arena>> arenas;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& a = arenas[threads];
  if (!a) a = std::make_unique<tbb::task_arena>(threads);
  return *a;
}

}  // namespace

void parallel_tasks(std::size_t n, int threads, const std::function<void(std::size_t)>& task) {
  const int T =
      static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(1, threads)), n));
  if (T <= 1) {
    for (std::size_t k = 0; k < n; ++k) task(k);
    return;
  }
  // T workers each take the next task as they free up (tasks in index order: a caller puts the
  // longest first, and the short ones fill the gaps at the end).
  std::atomic<std::size_t> next{0};
  arena(T).execute([&] {
    tbb::parallel_for(
        0, T,
        [&](int) {
          for (std::size_t k = next++; k < n; k = next++) task(k);
        },
        tbb::static_partitioner());
  });
}

}  // namespace axo::ident
