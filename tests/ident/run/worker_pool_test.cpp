// The persistent worker pool (run/worker_pool.hpp): every task runs exactly once, on at most the
// threads asked for, the caller returns only when all are done, and a task's exception reaches
// the caller.
#include "axo/ident/run/worker_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

using axo::ident::parallel_tasks;

TEST(WorkerPool, RunsEveryTaskOnceWhateverTheThreadCount) {
  for (int threads : {1, 2, 3, 8}) {
    for (std::size_t n : {0u, 1u, 2u, 7u, 100u}) {
      std::vector<std::atomic<int>> runs(n);
      parallel_tasks(n, threads, [&](std::size_t k) { runs[k].fetch_add(1); });
      for (std::size_t k = 0; k < n; ++k)
        EXPECT_EQ(runs[k].load(), 1) << "task " << k << " of " << n << ", threads " << threads;
    }
  }
}

TEST(WorkerPool, UsesNoMoreThreadsThanAsked) {
  for (int threads : {1, 2}) {
    std::mutex m;
    std::set<std::thread::id> seen;
    parallel_tasks(64, threads, [&](std::size_t) {
      volatile double s = 0;
      for (int i = 0; i < 20000; ++i) s = s + i;
      const std::lock_guard<std::mutex> lock(m);
      seen.insert(std::this_thread::get_id());
    });
    EXPECT_LE(seen.size(), static_cast<std::size_t>(threads));
    if (threads == 1) {
      EXPECT_EQ(*seen.begin(), std::this_thread::get_id());  // the caller itself
    }
  }
}

TEST(WorkerPool, PassesATasksExceptionToTheCaller) {
  for (int threads : {1, 2}) {
    EXPECT_THROW(parallel_tasks(10, threads,
                                [](std::size_t k) {
                                  if (k == 6) throw std::runtime_error("task 6 failed");
                                }),
                 std::runtime_error);
  }
}
