#include "stop_signals.hpp"

#include <csignal>
#include <mutex>

namespace groove::app {

namespace {
volatile std::sig_atomic_t g_signal = 0;
extern "C" void onSignal(int sig) { g_signal = sig; }

std::mutex g_mutex;
int g_guards = 0;
void (*g_old_int)(int) = SIG_DFL;
void (*g_old_term)(int) = SIG_DFL;
}  // namespace

StopSignals::StopSignals() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_guards++ == 0) {
    g_signal = 0;
    g_old_int = std::signal(SIGINT, onSignal);
    g_old_term = std::signal(SIGTERM, onSignal);
  }
}

StopSignals::~StopSignals() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (--g_guards == 0) {
    std::signal(SIGINT, g_old_int);
    std::signal(SIGTERM, g_old_term);
  }
}

int StopSignals::received() { return int(g_signal); }

}  // namespace groove::app
