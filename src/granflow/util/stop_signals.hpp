#pragma once
// Signals that ask a running simulation to stop cleanly: SIGINT (Ctrl-C), SIGTERM (kill, batch
// schedulers, timeout), SIGHUP (a closed terminal) and SIGPIPE (output piped into a program that
// has exited) and SIGUSR2 (what scripts/granflow-mpirun sends through mpirun, which forwards
// only that kind of signal to every rank). The handler only records the signal. The time loop
// checks it between steps and long loops inside a step (sub-steps, nonlinear iterations) check it
// too, so that any run stops within a step's sub-step; then the state of the last completed step is
// written as a checkpoint and the program exits with 128 + the signal number.
//
// The checks are collective (one reduction), so that every rank stops at the same point even when
// the signal reached only some of them.

#include <mpi.h>

#include <exception>
#include <string>

namespace granflow {

void installStopSignalHandlers();
int pendingStopSignal();  // the signal this process received, or 0
void clearStopSignal();

// Collective: true when any rank has received a stop signal; remembers which (see below).
bool stopRequested(MPI_Comm comm);
// The signal the last stopRequested() agreed on (the largest number any rank received), or 0.
int agreedStopSignal();
std::string signalName(int signal_number);  // "SIGTERM", ...

// Thrown where a loop inside a step sees a stop request; the driver rolls the step back.
class StopRequested : public std::exception {
 public:
  const char* what() const noexcept override { return "stopped by a signal"; }
};

// Collective: throws StopRequested when stopRequested(comm).
void throwIfStopRequested(MPI_Comm comm);

}  // namespace granflow
