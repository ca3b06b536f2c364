#include "granflow/util/stop_signals.hpp"

#include <csignal>

namespace granflow {
namespace {
volatile std::sig_atomic_t g_stop_signal = 0;
int g_agreed_signal = 0;
extern "C" void recordStopSignal(int signal_number) {
  g_stop_signal = signal_number;
}
constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGUSR2};
}  // namespace

void installStopSignalHandlers() {
  struct sigaction action {};
  action.sa_handler = recordStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  for (int signal_number : kStopSignals) sigaction(signal_number, &action, nullptr);
}

int pendingStopSignal() {
  return static_cast<int>(g_stop_signal);
}
void clearStopSignal() {
  g_stop_signal = 0;
  g_agreed_signal = 0;
}

bool stopRequested(MPI_Comm comm) {
  int mine = pendingStopSignal(), any = 0;
  MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, comm);
  if (any) g_agreed_signal = any;
  return any != 0;
}

int agreedStopSignal() {
  return g_agreed_signal;
}

std::string signalName(int signal_number) {
  switch (signal_number) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
    case SIGPIPE:
      return "SIGPIPE";
    case SIGUSR2:
      return "SIGUSR2";
    default:
      return "signal " + std::to_string(signal_number);
  }
}

void throwIfStopRequested(MPI_Comm comm) {
  if (stopRequested(comm)) throw StopRequested();
}

}  // namespace granflow
