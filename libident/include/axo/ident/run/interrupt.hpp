// Stopping long work when the user asks (Ctrl-C, SIGTERM): the first request sets one process-wide
// flag and says "stopping" on stderr; the long loops (optimizer generations, Ceres iterations,
// NLopt evaluations, simulated ticks) poll it and unwind by throwing `Interrupted`, so what had
// finished (checkpointed starts) is kept and nothing half-done is written. A second SIGINT ends
// the process at once with exit code 130 (the shell's code for "killed by SIGINT").
#pragma once

#include <atomic>
#include <stdexcept>

namespace axo::ident {

/// Thrown by long work that stopped on request; tools catch it and exit 130 with no output file.
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

/// Installs the SIGINT and SIGTERM handlers for the tool named `tool` (used in the "stopping"
/// message). The first SIGINT or SIGTERM sets the stop flag; a second SIGINT calls _exit(130).
void install_interrupt_handlers(const char* tool);

/// The process-wide stop flag the handlers set (tests and embedding code may set it too).
std::atomic<bool>& stop_flag() noexcept;

inline bool stop_requested() noexcept { return stop_flag().load(std::memory_order_relaxed); }

/// Throws Interrupted when a stop was requested.
inline void throw_if_stop_requested() {
  if (stop_requested()) throw Interrupted();
}

/// The exit code of an interrupted tool.
constexpr int kInterruptedExitCode = 130;

}  // namespace axo::ident
