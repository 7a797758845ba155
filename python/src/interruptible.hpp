// Long library calls from Python that Ctrl-C stops: the work runs on a worker thread with the GIL
// released while the calling (main) thread polls Python's signal handlers every 50 ms, hands the
// work's progress lines to the caller's callback, and on KeyboardInterrupt sets the library's stop
// flag (run/interrupt.hpp), waits for the work to unwind (it polls that flag in every optimizer
// generation, Ceres iteration and simulated tick), clears the flag and raises KeyboardInterrupt.
// An exception the work throws is re-thrown on the calling thread.
#pragma once

#include <pybind11/pybind11.h>

#include <chrono>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <optional>
#include <string>

#include "axo/ident/run/interrupt.hpp"

namespace axo::python {

namespace py = pybind11;

/// Progress lines from the worker, delivered on the calling thread.
class ProgressQueue {
 public:
  void push(std::string line) {
    std::lock_guard<std::mutex> lock(m_);
    lines_.push_back(std::move(line));
  }
  void deliver(const py::object& callback) {
    std::deque<std::string> now;
    {
      std::lock_guard<std::mutex> lock(m_);
      now.swap(lines_);
    }
    if (!callback.is_none())
      for (const auto& l : now) callback(l);
  }

 private:
  std::mutex m_;
  std::deque<std::string> lines_;
};

template <class Result>
Result run_interruptible(const std::function<Result(ProgressQueue&)>& work,
                         const py::object& progress) {
  ProgressQueue queue;
  ident::stop_flag().store(false);
  std::future<Result> done;
  {
    py::gil_scoped_release release;
    done = std::async(std::launch::async, [&] { return work(queue); });
  }
  while (true) {
    std::future_status status;
    {
      py::gil_scoped_release release;
      status = done.wait_for(std::chrono::milliseconds(50));
    }
    try {
      queue.deliver(progress);
      if (status == std::future_status::ready) break;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // KeyboardInterrupt
    } catch (py::error_already_set&) {
      // Ctrl-C, or the callback raised: stop the work, let it unwind, then raise that.
      ident::stop_flag().store(true);
      {
        py::gil_scoped_release release;
        done.wait();
      }
      ident::stop_flag().store(false);
      throw;
    }
  }
  return done.get();
}

}  // namespace axo::python
