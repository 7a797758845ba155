// Long library calls from Python that Ctrl-C stops: the work runs on a worker thread with the GIL
// released while the calling (main) thread polls Python's signal handlers every 50 ms, hands the
// work's progress lines to the caller's callback, and on KeyboardInterrupt sets the library's stop
// flag (run/interrupt.hpp), waits for the work to unwind (it polls that flag in every optimizer
// generation, Ceres iteration and simulated tick), clears the flag and raises KeyboardInterrupt.
// An exception the work throws is re-thrown on the calling thread.
//
// The callback receives Progress objects (bound in fits.cpp): kind "message" for each line the
// command line prints on stdout (text only), kind "progress" for each update of a progress meter
// (run/progress_meter.hpp: phase, done, budget, units, best objective, rate, elapsed, remaining,
// at the terminal's rate), delivered in the order they came.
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
#include "axo/ident/run/progress_meter.hpp"

namespace axo::python {

namespace py = pybind11;

/// What the callback receives: a message line, or a meter's update.
struct Progress {
  std::string kind;            ///< "message" or "progress"
  ident::ProgressEvent event;  ///< for a message, only its text
};

/// Progress from the worker, delivered on the calling thread.
class ProgressQueue {
 public:
  void push(std::string line) {
    ident::ProgressEvent e;
    e.text = std::move(line);
    push_progress({"message", std::move(e)});
  }
  void push_progress(Progress p) {
    std::lock_guard<std::mutex> lock(m_);
    items_.push_back(std::move(p));
  }
  void deliver(const py::object& callback) {
    std::deque<Progress> now;
    {
      std::lock_guard<std::mutex> lock(m_);
      now.swap(items_);
    }
    if (!callback.is_none())
      for (auto& p : now) callback(py::cast(std::move(p)));
  }

 private:
  std::mutex m_;
  std::deque<Progress> items_;
};

/// The meters' updates go to `queue` while it lives; the sink before is put back after.
class MeterEventsTo {
 public:
  explicit MeterEventsTo(ProgressQueue& queue)
      : before_(ident::set_progress_sink([&queue](const ident::ProgressEvent& e) {
          queue.push_progress({"progress", e});
        })) {}
  ~MeterEventsTo() { ident::set_progress_sink(std::move(before_)); }
  MeterEventsTo(const MeterEventsTo&) = delete;
  MeterEventsTo& operator=(const MeterEventsTo&) = delete;

 private:
  ident::ProgressSink before_;
};

template <class Result>
Result run_interruptible(const std::function<Result(ProgressQueue&)>& work,
                         const py::object& progress) {
  ProgressQueue queue;
  const MeterEventsTo events(queue);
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
