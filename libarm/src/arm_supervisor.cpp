#include "axo/arm/arm_supervisor.hpp"

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace axo::arm {

namespace {

volatile std::sig_atomic_t g_child = 0;

extern "C" void forward_to_child(int sig) {
  if (g_child > 0) ::kill(static_cast<pid_t>(g_child), sig);
}

constexpr int kForwarded[] = {SIGINT,  SIGTERM, SIGHUP,    SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM,
                              SIGXCPU, SIGXFSZ, SIGVTALRM, SIGPROF, SIGIO,   SIGPWR};

std::string signal_name(int sig) {
  const char* a = ::sigabbrev_np(sig);
  return a ? std::string("SIG") + a : "signal " + std::to_string(sig);
}

}  // namespace

int run_supervised(const ZeroFrame& frame, const std::function<int()>& control,
                   const std::function<void(const std::string&)>& say) {
  std::fflush(nullptr);  // nothing buffered is written twice
  // The forwarded signals are held across the fork, so that none reaches the parent before it
  // forwards them (the child keeps the handlers installed before the fork).
  sigset_t hold, before;
  sigemptyset(&hold);
  for (int s : kForwarded) sigaddset(&hold, s);
  ::sigprocmask(SIG_BLOCK, &hold, &before);
  const pid_t parent = ::getpid();
  const pid_t child = ::fork();
  if (child < 0) {
    ::sigprocmask(SIG_SETMASK, &before, nullptr);
    throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  }
  if (child == 0) {
    ::sigprocmask(SIG_SETMASK, &before, nullptr);
    // The control process. If the supervisor dies, stop in order (and if it died before this
    // line, at once).
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::raise(SIGTERM);
    int code = 1;
    try {
      code = control();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "axo-arm: %s\n", e.what());
    }
    std::fflush(nullptr);
    ::_exit(code);
  }
  // The supervisor.
  g_child = child;
  struct sigaction sa {};
  sigemptyset(&sa.sa_mask);
  sa.sa_handler = forward_to_child;
  sa.sa_flags = SA_RESTART;
  for (int s : kForwarded) sigaction(s, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
  ::sigprocmask(SIG_SETMASK, &before, nullptr);
  say("control process pid " + std::to_string(child) + ", supervised by pid " +
      std::to_string(parent));
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  frame.write_twice();  // first: whatever happened, the drivers off
  g_child = 0;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) {
    say("the control process (pid " + std::to_string(child) + ") was killed by " +
        signal_name(WTERMSIG(status)) + "; the supervisor disabled the drivers");
    return 2;
  }
  return 2;
}

}  // namespace axo::arm
