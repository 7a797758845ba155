// How axo-arm's process answers signals, so that no way of ending it leaves current on the wire.
//
// - SIGINT, SIGTERM: a stop request; the loop sees it within one wait slice (20 ms), commands
//   zero current and ends normally (exit 0).
// - SIGHUP: a pack reload request.
// - Every other signal whose default action ends the process and that can be caught, asynchronous
//   ones (SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF, SIGXCPU, SIGXFSZ, SIGPIPE, SIGIO,
//   SIGPWR, SIGSYS, SIGTRAP): the handler writes the zero frame on the device at once (write(2),
//   async-signal-safe), then the loop ends as a fault (`signal`, exit 2).
// - Synchronous faults (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT): the handler writes the zero
//   frame, restores the default action and re-raises: the process dies of the signal, the drivers
//   off. (It runs on an alternate stack, so a stack overflow is covered too.)
// What no process can catch (SIGKILL, the OOM killer) is the supervisor's (arm_supervisor.hpp).
//
// The zero frame is written twice: if the signal interrupted a command half written, the first
// copy may complete that command (the firmware takes the next 10 characters after a '$'), and the
// second is then read whole, so the last command the board applies is the disabling one.
#pragma once

#include <cstddef>
#include <string_view>

namespace axo::arm {

/// The bytes that stop the drivers on a device: its file descriptor and the disabling command
/// (the ESCON board's `$0000000000`, the real-time core's `S`). fd -1: the link has none.
struct ZeroFrame {
  int fd{-1};
  char bytes[24]{};
  std::size_t size{0};
  /// A frame for `fd` (bytes truncated to 24).
  static ZeroFrame of(int fd, std::string_view bytes);
  /// Writes the frame twice with write(2) only: async-signal-safe, never throws.
  void write_twice() const noexcept;
};

/// Installs the handlers above; `frame` is what the fatal-signal handlers write (fd -1: nothing).
/// No SA_RESTART, so a blocking wait returns EINTR.
void install_arm_signal_handlers(const ZeroFrame& frame = {});
/// The signals of the third and fourth kind above, for tests and the docs.
const int* arm_fatal_signals(std::size_t& count);

bool arm_stop_requested() noexcept;
/// True once per SIGHUP.
bool arm_take_reload_request() noexcept;
/// The asynchronous fatal signal that arrived (0: none).
int arm_fatal_signal() noexcept;

/// Brackets every command a link writes. begin: false once a fatal signal has come (then send
/// nothing but the zero frame); end: writes the zero frame if a fatal signal came meanwhile. A
/// fatal signal's handler does not write while a command is being written, so the zero frame is
/// always the last thing on the wire. CommandWindow does both.
bool arm_command_begin() noexcept;
void arm_command_end() noexcept;
struct CommandWindow {
  const bool open = arm_command_begin();
  CommandWindow() = default;
  CommandWindow(const CommandWindow&) = delete;
  CommandWindow& operator=(const CommandWindow&) = delete;
  ~CommandWindow() { arm_command_end(); }
};

/// For tests and embedding: what the handlers set.
void request_arm_stop();
void request_arm_reload();
void clear_arm_requests();

}  // namespace axo::arm
