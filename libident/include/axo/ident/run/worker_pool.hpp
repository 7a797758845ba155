// The persistent worker pool of the batch evaluations: oneTBB's thread pool, kept for
// the life of the process, so a population or a Jacobian is spread over threads without creating
// or joining any. `parallel_tasks(n, threads, task)` runs task(0) ... task(n - 1) on at most
// `threads` workers (the calling thread among them) and returns when all are done; each worker
// takes the next task in index order as it frees up, so a caller that numbers its tasks longest
// first gets the short ones filling the gaps at the end (uneven tasks still share the cores).
//
// Determinism: each task must write only its own output slot and read nothing another task
// writes; whatever thread runs it, and in whatever order, the results are then bit-identical for
// any thread count. Reductions are left to the caller, in a fixed order, after the tasks.
// An exception thrown by a task (e.g. Interrupted) is passed on to the caller once all tasks have
// stopped.
#pragma once

#include <cstddef>
#include <functional>

namespace axo::ident {

void parallel_tasks(std::size_t n, int threads, const std::function<void(std::size_t)>& task);

}  // namespace axo::ident
