#pragma once
// SIGINT / SIGTERM ask a running simulation to stop cleanly: the handler only records the
// signal; the time loop checks it between steps, writes a checkpoint and exits.

namespace granflow {

void installStopSignalHandlers();
int pendingStopSignal();  // the signal received (SIGINT, SIGTERM) or 0
void clearStopSignal();

}  // namespace granflow
