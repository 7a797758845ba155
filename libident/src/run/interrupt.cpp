#include "axo/ident/run/interrupt.hpp"

#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>

namespace axo::ident {

namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_requests{0};
char g_message[160] = "stopping\n";

void on_signal(int sig) {
  // Async-signal-safe only: atomics, write(2), _exit(2).
  const int n = g_requests.fetch_add(1) + 1;
  if (n > 1 && sig == SIGINT) {
    static const char again[] = "interrupted again: exiting now\n";
    (void)!::write(2, again, sizeof again - 1);
    ::_exit(kInterruptedExitCode);
  }
  g_stop.store(true);
  if (n == 1) (void)!::write(2, g_message, std::strlen(g_message));
}

}  // namespace

std::atomic<bool>& stop_flag() noexcept { return g_stop; }

void install_interrupt_handlers(const char* tool) {
  std::snprintf(g_message, sizeof g_message,
                "\n%s: stopping (finished work is kept; Ctrl-C again to quit at once)\n", tool);
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace axo::ident
