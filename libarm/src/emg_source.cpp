#include "axo/arm/emg_source.hpp"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace axo::arm {

bool parse_emg_row(const char* b, const char* e, int default_band, EmgRow& row,
                   bool& malformed) noexcept {
  malformed = false;
  while (b < e && (*b == ' ' || *b == '\t')) ++b;
  while (e > b && (e[-1] == '\r' || e[-1] == ' ' || e[-1] == '\t')) --e;
  if (b == e) return false;
  if (*b == 't' || *b == 'b') return false;  // header: time,... or band,...
  double f[10];
  int n = 0;
  const char* p = b;
  for (;;) {
    const char* comma = p;
    while (comma < e && *comma != ',') ++comma;
    const char* fb = p;
    const char* fe = comma;
    while (fb < fe && *fb == ' ') ++fb;
    while (fe > fb && fe[-1] == ' ') --fe;
    if (n == 10 || fb == fe) {
      malformed = true;
      return false;
    }
    const auto r = std::from_chars(fb, fe, f[n]);
    if (r.ec != std::errc() || r.ptr != fe || !std::isfinite(f[n])) {
      malformed = true;
      return false;
    }
    ++n;
    if (comma == e) break;
    p = comma + 1;
  }
  int k = 0;
  if (n == 10) {
    if (f[0] != 0 && f[0] != 1) {
      malformed = true;
      return false;
    }
    row.band = static_cast<int>(f[0]);
    k = 1;
  } else if (n == 9) {
    row.band = default_band;
  } else {
    malformed = true;
    return false;
  }
  row.time_s = f[k];
  for (int i = 0; i < 8; ++i) {
    const double v = f[k + 1 + i];
    if (v != std::floor(v) || v < -128 || v > 127) {
      malformed = true;
      return false;
    }
    row.pods[static_cast<std::size_t>(i)] = static_cast<int>(v);
  }
  return true;
}

EmgSource::EmgSource(const std::string& spec, int default_band) : default_band_(default_band) {
  rows_.reserve(1024);
  if (spec == "-") {
    fd_ = STDIN_FILENO;
    owns_fd_ = false;
  } else {
    struct stat st {};
    if (::stat(spec.c_str(), &st) != 0)
      throw std::runtime_error("--emg " + spec + ": " + std::strerror(errno));
    if (S_ISSOCK(st.st_mode)) {
      fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
      sockaddr_un addr{};
      addr.sun_family = AF_UNIX;
      if (spec.size() >= sizeof addr.sun_path)
        throw std::runtime_error("--emg " + spec + ": socket path too long");
      std::memcpy(addr.sun_path, spec.c_str(), spec.size() + 1);
      if (fd_ < 0 || ::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
        const std::string why = std::strerror(errno);
        if (fd_ >= 0) ::close(fd_);
        throw std::runtime_error("--emg " + spec + ": cannot connect to the socket: " + why);
      }
    } else {
      regular_file_ = S_ISREG(st.st_mode);
      fd_ = ::open(spec.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
      if (fd_ < 0)
        throw std::runtime_error("--emg " + spec + ": cannot open: " + std::strerror(errno));
    }
  }
  const int flags = ::fcntl(fd_, F_GETFL);
  ::fcntl(fd_, F_SETFL, flags | O_NONBLOCK);
}

EmgSource::~EmgSource() {
  if (owns_fd_ && fd_ >= 0) ::close(fd_);
}

void EmgSource::finish_line() {
  if (overlong_) {
    ++bad_;
  } else {
    EmgRow r;
    bool malformed = false;
    if (parse_emg_row(line_.data(), line_.data() + line_len_, default_band_, r, malformed)) {
      ++good_;
      if (rows_.size() < rows_.capacity()) rows_.push_back(r);
    } else if (malformed) {
      ++bad_;
    }
  }
  line_len_ = 0;
  overlong_ = false;
}

void EmgSource::read_available() {
  if (ended_ && !regular_file_) return;
  char buf[4096];
  for (int rounds = 0; rounds < 16; ++rounds) {
    const ssize_t got = ::read(fd_, buf, sizeof buf);
    if (got < 0) {
      if (errno == EAGAIN || errno == EINTR) return;
      ended_ = true;
      return;
    }
    if (got == 0) {  // EOF: a writer closed the FIFO / socket; a regular file may still grow
      ended_ = true;
      return;
    }
    for (ssize_t i = 0; i < got; ++i) {
      const char c = buf[i];
      if (c == '\n') {
        finish_line();
      } else if (line_len_ < line_.size()) {
        line_[line_len_++] = c;
      } else {
        overlong_ = true;
      }
    }
  }
}

std::string emg_row_text(const EmgRow& row) {
  char buf[160];
  int n = std::snprintf(buf, sizeof buf, "%d,%.6f", row.band, row.time_s);
  for (int p : row.pods)
    n += std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), ",%d", p);
  return std::string(buf, static_cast<std::size_t>(n));
}

}  // namespace axo::arm
