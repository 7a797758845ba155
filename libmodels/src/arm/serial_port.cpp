#include "axo/arm/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstring>

namespace axo::arm {

namespace {

speed_t to_speed(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 500000:
      return B500000;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 2000000:
      return B2000000;
    default:
      return 0;
  }
}

}  // namespace

SerialSpec parse_serial_spec(const std::string& text, int default_baud) {
  SerialSpec s;
  s.baud = default_baud;
  s.device = text;
  const auto colon = text.rfind(':');
  if (colon != std::string::npos) {
    const std::string b = text.substr(colon + 1);
    int v = 0;
    const auto r = std::from_chars(b.data(), b.data() + b.size(), v);
    if (b.empty() || r.ec != std::errc() || r.ptr != b.data() + b.size() || v <= 0)
      throw SerialError("'" + text + "': the baud rate '" + b + "' is not a positive integer");
    s.baud = v;
    s.device = text.substr(0, colon);
  }
  if (s.device.empty()) throw SerialError("'" + text + "': no device named");
  return s;
}

std::string make_raw(int fd, int baud) {
  termios t{};
  if (::tcgetattr(fd, &t) != 0) return std::string("not a terminal: ") + std::strerror(errno);
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB | PARENB);
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  const speed_t sp = to_speed(baud);
  if (sp == 0)
    return "baud rate " + std::to_string(baud) +
           " is not one termios knows (9600 ... 230400, 460800, 921600, 1000000, 2000000)";
  ::cfsetispeed(&t, sp);
  ::cfsetospeed(&t, sp);
  if (::tcsetattr(fd, TCSANOW, &t) != 0) return std::string("tcsetattr: ") + std::strerror(errno);
  return "";
}

SerialPort::SerialPort(const std::string& device, int baud) : device_(device) {
  fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw SerialError(device + ": cannot open: " + std::strerror(errno));
  const std::string err = make_raw(fd_, baud);
  if (!err.empty()) {
    ::close(fd_);
    fd_ = -1;
    throw SerialError(device + ": " + err);
  }
  ::tcflush(fd_, TCIOFLUSH);
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

std::size_t SerialPort::read_some(char* buf, std::size_t n, int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms < 0 ? 0 : timeout_ms);
  if (r < 0) {
    if (errno == EINTR) return 0;
    throw SerialError(device_ + ": poll: " + std::strerror(errno));
  }
  if (r == 0) return 0;
  if (p.revents & POLLIN) {
    const ssize_t got = ::read(fd_, buf, n);
    if (got > 0) return static_cast<std::size_t>(got);
    if (got < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
    throw SerialError(device_ + (got == 0 ? ": closed by the other side"
                                          : std::string(": read: ") + std::strerror(errno)));
  }
  if (p.revents & (POLLHUP | POLLERR | POLLNVAL))
    throw SerialError(device_ + ": the device hung up");
  return 0;
}

void SerialPort::write_all(std::string_view bytes) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(50);
  while (!bytes.empty()) {
    const ssize_t w = ::write(fd_, bytes.data(), bytes.size());
    if (w > 0) {
      bytes.remove_prefix(static_cast<std::size_t>(w));
      continue;
    }
    if (w < 0 && errno != EAGAIN && errno != EINTR)
      throw SerialError(device_ + ": write: " + std::strerror(errno));
    if (std::chrono::steady_clock::now() > deadline)
      throw SerialError(device_ + ": write: the device accepts no more data");
    pollfd p{fd_, POLLOUT, 0};
    ::poll(&p, 1, 5);
  }
}

bool SerialPort::try_write_all(std::string_view bytes) noexcept {
  try {
    write_all(bytes);
    return true;
  } catch (...) {
    return false;
  }
}

}  // namespace axo::arm
