#include "axo/arm/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>

namespace axo::arm {

namespace {

/// The process holding an flock on the file open as `fd`, from /proc/locks ("" when it cannot be
/// told): "pid 1234 (axo-arm)".
std::string lock_holder(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) return "";
  std::ifstream locks("/proc/locks");
  std::string line;
  while (std::getline(locks, line)) {
    // "1: FLOCK  ADVISORY  WRITE 1234 00:19:3 0 EOF"
    std::istringstream in(line);
    std::string id, kind, mode, access, where;
    long pid = 0;
    if (!(in >> id >> kind >> mode >> access >> pid >> where) || kind != "FLOCK") continue;
    unsigned maj = 0, min = 0;
    unsigned long ino = 0;
    if (std::sscanf(where.c_str(), "%x:%x:%lu", &maj, &min, &ino) != 3) continue;
    if (ino != st.st_ino || makedev(maj, min) != st.st_dev) continue;
    std::ifstream comm("/proc/" + std::to_string(pid) + "/comm");
    std::string name;
    std::getline(comm, name);
    return "pid " + std::to_string(pid) + (name.empty() ? "" : " (" + name + ")");
  }
  return "";
}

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
  // One controller per board: an advisory lock on the device (works for every user, on ptys
  // too), taken before anything is set or sent, then TIOCEXCL (other non-root opens fail).
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    const std::string holder = e == EWOULDBLOCK ? lock_holder(fd_) : "";
    ::close(fd_);
    fd_ = -1;
    if (e == EWOULDBLOCK)
      throw SerialError(device + ": in use by another controller" +
                        (holder.empty() ? "" : " (" + holder + ")") +
                        ": one axo-arm per board; nothing was sent");
    throw SerialError(device + ": cannot lock: " + std::strerror(e));
  }
  exclusive_ = ::ioctl(fd_, TIOCEXCL) == 0;
  const std::string err = make_raw(fd_, baud);
  if (!err.empty()) {
    ::close(fd_);
    fd_ = -1;
    throw SerialError(device + ": " + err);
  }
  ::tcflush(fd_, TCIOFLUSH);
}

SerialPort::~SerialPort() {
  if (fd_ < 0) return;
  if (exclusive_) ::ioctl(fd_, TIOCNXCL);  // the next controller may open it
  ::close(fd_);                            // releases the lock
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
