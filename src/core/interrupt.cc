#include "core/interrupt.h"

#include <atomic>
#include <csignal>

namespace dmiasim {
namespace {

std::atomic<int> g_signal{0};
std::atomic<bool> g_installed{false};

extern "C" void on_interrupt(int sig) {
  int expected = 0;
  if (!g_signal.compare_exchange_strong(expected, sig)) {
    // Second signal: give the default action back so the next one terminates at once.
    std::signal(sig, SIG_DFL);
  }
}

}  // namespace

void install_interrupt_handlers() {
  if (g_installed.exchange(true)) return;
  struct sigaction sa = {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking write returns EINTR and the caller checks the flag
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool interrupt_requested() { return g_signal.load(std::memory_order_relaxed) != 0; }

int interrupt_signal() { return g_signal.load(std::memory_order_relaxed); }

int interrupt_exit_code() {
  const int s = interrupt_signal();
  return s == 0 ? 0 : 128 + s;
}

void request_interrupt(int signal) {
  int expected = 0;
  g_signal.compare_exchange_strong(expected, signal);
}

void clear_interrupt() { g_signal.store(0); }

}  // namespace dmiasim
