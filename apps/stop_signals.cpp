#include "stop_signals.hpp"

#include <signal.h>

#include <atomic>

namespace hopper::cli {
namespace {

std::atomic<bool> g_stop{false};  // lock-free: safe to set from a signal handler
volatile sig_atomic_t g_signal = 0;

extern "C" void on_stop_signal(int sig) {
  g_signal = sig;
  g_stop.store(true);
}

}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND | SA_RESTART;  // the second signal takes the default action
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

Interrupt interrupt_flag() { return Interrupt{&g_stop}; }

void throw_if_interrupted(const Outcome& result) {
  if (result.termination == Termination::interrupted) throw Interrupted(result.message);
}

int stop_signal() { return g_signal; }

const char* stop_signal_name() {
  return g_signal == SIGINT ? "SIGINT" : g_signal == SIGTERM ? "SIGTERM" : "a signal";
}

}  // namespace hopper::cli
