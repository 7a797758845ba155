// A serial device in raw mode (termios): no echo, no line discipline, no flow control, 8N1, the
// given baud rate, non-blocking reads with a poll() timeout. Also used on the pseudo-terminals of
// the simulated board (a pty accepts any baud setting and ignores it).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace axo::arm {

class SerialError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "DEVICE" or "DEVICE:BAUD" (e.g. "/dev/ttyACM0:230400"); the baud defaults to `default_baud`.
struct SerialSpec {
  std::string device;
  int baud{230400};
};
/// Throws SerialError for an empty device or a baud that is not a number.
SerialSpec parse_serial_spec(const std::string& text, int default_baud = 230400);

class SerialPort {
 public:
  /// Opens, locks and configures; throws SerialError naming the device and the reason (no such
  /// device, permission, in use by another controller (naming its process where /proc/locks
  /// tells), not a terminal, a baud rate termios does not know). The device is held exclusively:
  /// an flock on it (every axo-arm takes it first, before setting or sending anything) and
  /// TIOCEXCL (other non-root programs cannot open it meanwhile).
  SerialPort(const std::string& device, int baud);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  /// Up to n bytes; waits at most timeout_ms for the first. Returns 0 on timeout (or EINTR);
  /// throws SerialError when the device fails or hangs up.
  std::size_t read_some(char* buf, std::size_t n, int timeout_ms);
  /// Writes everything or throws SerialError (waits at most 50 ms for room).
  void write_all(std::string_view bytes);
  /// Best effort, never throws (for the zero command on every exit path).
  bool try_write_all(std::string_view bytes) noexcept;
  int fd() const noexcept { return fd_; }
  const std::string& device() const noexcept { return device_; }

 private:
  std::string device_;
  int fd_{-1};
  bool exclusive_{false};
};

/// Puts a terminal file descriptor into raw mode at `baud`; returns an error text or "".
std::string make_raw(int fd, int baud);

}  // namespace axo::arm
