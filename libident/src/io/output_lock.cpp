#include "axo/ident/io/output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "axo/ident/io/input_error.hpp"

namespace axo::ident {

namespace {

/// This process's command line, its arguments separated by spaces (from /proc/self/cmdline).
std::string own_command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (char& c : raw)
    if (c == '\0') c = ' ';
  while (!raw.empty() && raw.back() == ' ') raw.pop_back();
  return raw;
}

/// Who holds the lock, as the holder wrote it ("pid 123: axo-fit-motor joint ...").
std::string holder(int fd) {
  char buf[1024];
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string text(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text.empty() ? "another process" : text;
}

/// Whether `fd` is still the file at `path` (a run that ended removes it; one that opened it just
/// before would otherwise lock a file no later run sees).
bool still_at(int fd, const std::string& path) {
  struct stat a {
  }, b{};
  return ::fstat(fd, &a) == 0 && ::stat(path.c_str(), &b) == 0 && a.st_dev == b.st_dev &&
         a.st_ino == b.st_ino;
}

}  // namespace

OutputLock::OutputLock(const std::string& option, const std::string& output) {
  std::string name = output;  // a folder's lock beside it, not in it
  while (name.size() > 1 && name.back() == '/') name.pop_back();
  path_ = name + ".lock";
  for (int attempt = 0; attempt < 5; ++attempt) {
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      throw InputError(path_, 0, option + ": cannot create the lock file: " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const std::string who = holder(fd);
      ::close(fd);
      throw InputError(output, 0,
                       option + ": another run is writing it (" + who + "; lock " + path_ +
                           "): wait for it to end, or choose another " + option);
    }
    if (!still_at(fd, path_)) {  // the holder ended and removed it between our open and flock
      ::close(fd);
      continue;
    }
    std::ostringstream who;
    who << "pid " << ::getpid() << ": " << own_command_line() << "\n";
    const std::string text = who.str();
    if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, text.data(), text.size(), 0) < 0) {
      // The lock is held all the same; the holder's name is only for the refusal's message.
    }
    fd_ = fd;
    return;
  }
  throw InputError(path_, 0, option + ": the lock file keeps changing: another run is starting");
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // removed while held: a run waiting on it sees it gone and retries
  ::close(fd_);
}

}  // namespace axo::ident
