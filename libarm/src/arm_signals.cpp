#include "axo/arm/arm_signals.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstring>
#include <vector>

namespace axo::arm {

namespace {

volatile std::sig_atomic_t g_stop = 0;
volatile std::sig_atomic_t g_reload = 0;
// Lock-free atomics: async-signal-safe, and seen by every thread (a signal sent to the process
// may run its handler on any of them).
std::atomic<int> g_fatal{0};
std::atomic<int> g_sending{0};
static_assert(std::atomic<int>::is_always_lock_free);
ZeroFrame g_frame;  // written before the handlers are installed, only read by them

constexpr int kAsynchronous[] = {SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF, SIGXCPU,
                                 SIGXFSZ, SIGPIPE, SIGIO,   SIGPWR,  SIGSYS,    SIGTRAP};
constexpr int kSynchronous[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
const std::vector<int> kFatal = [] {
  std::vector<int> v(std::begin(kAsynchronous), std::end(kAsynchronous));
  v.insert(v.end(), std::begin(kSynchronous), std::end(kSynchronous));
  return v;
}();

extern "C" void on_stop_signal(int) { g_stop = 1; }
extern "C" void on_reload_signal(int) { g_reload = 1; }
extern "C" void on_fatal_signal(int sig) {
  int none = 0;
  g_fatal.compare_exchange_strong(none, sig);
  // While a link writes a command, the writer sends the zero frame itself right after it
  // (arm_command_end), so that the zero frame is the last thing on the wire.
  if (g_sending.load() == 0) g_frame.write_twice();
}
extern "C" void on_synchronous_fault(int sig) {
  g_frame.write_twice();
  std::signal(sig, SIG_DFL);  // async-signal-safe; then die of it, as the default would
  ::raise(sig);
}

}  // namespace

ZeroFrame ZeroFrame::of(int fd, std::string_view b) {
  ZeroFrame f;
  f.fd = fd;
  f.size = std::min(b.size(), sizeof f.bytes);
  std::memcpy(f.bytes, b.data(), f.size);
  return f;
}

void ZeroFrame::write_twice() const noexcept {
  if (fd < 0 || size == 0) return;
  for (int k = 0; k < 2; ++k) {
    const char* p = bytes;
    std::size_t left = size;
    for (int tries = 0; left > 0 && tries < 100; ++tries) {
      const ssize_t w = ::write(fd, p, left);
      if (w > 0) {
        p += w;
        left -= static_cast<std::size_t>(w);
      }
    }
  }
}

void install_arm_signal_handlers(const ZeroFrame& frame) {
  g_frame = frame;
  // An alternate stack, so that a stack overflow's SIGSEGV still reaches its handler.
  static std::vector<char> alt(std::max<std::size_t>(SIGSTKSZ, 64 * 1024));
  stack_t ss{};
  ss.ss_sp = alt.data();
  ss.ss_size = alt.size();
  ::sigaltstack(&ss, nullptr);
  struct sigaction sa {};
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking wait returns EINTR
  sa.sa_handler = on_stop_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sa.sa_handler = on_reload_signal;
  sigaction(SIGHUP, &sa, nullptr);
  sa.sa_handler = on_fatal_signal;
  for (int s : kAsynchronous) sigaction(s, &sa, nullptr);
  sa.sa_handler = on_synchronous_fault;
  sa.sa_flags = SA_ONSTACK;
  for (int s : kSynchronous) sigaction(s, &sa, nullptr);
}

const int* arm_fatal_signals(std::size_t& count) {
  count = kFatal.size();
  return kFatal.data();
}

bool arm_stop_requested() noexcept { return g_stop != 0; }
bool arm_take_reload_request() noexcept {
  if (!g_reload) return false;
  g_reload = 0;
  return true;
}
int arm_fatal_signal() noexcept { return g_fatal.load(); }

bool arm_command_begin() noexcept {
  g_sending.store(1);
  return g_fatal.load() == 0;
}

void arm_command_end() noexcept {
  g_sending.store(0);
  if (g_fatal.load() != 0) g_frame.write_twice();
}

void request_arm_stop() { g_stop = 1; }
void request_arm_reload() { g_reload = 1; }
void clear_arm_requests() {
  g_stop = 0;
  g_reload = 0;
  g_fatal.store(0);
}

}  // namespace axo::arm
