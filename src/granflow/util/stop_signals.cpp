#include "granflow/util/stop_signals.hpp"

#include <csignal>

namespace granflow {
namespace {
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void recordStopSignal(int signal_number) {
  g_stop_signal = signal_number;
}
}  // namespace

void installStopSignalHandlers() {
  struct sigaction action {};
  action.sa_handler = recordStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int pendingStopSignal() {
  return static_cast<int>(g_stop_signal);
}
void clearStopSignal() {
  g_stop_signal = 0;
}

}  // namespace granflow
