#pragma once
// SIGINT, SIGTERM, SIGHUP and SIGPIPE (a closed stdout: `meltdem run x.in | head`) as a
// request, not a kill: the handler only sets a flag, which the step loop reduces over all
// ranks so every rank stops at the same step (after writing a final checkpoint). A phase
// that reaches no step boundary (a long set-up, a step stuck in a module's loop) would
// leave the request waiting: a deadline of MELTDEM_SIGNAL_GRACE_S seconds (default 10)
// after the signal ends the process with exit code 2 and a message, without a checkpoint,
// unless the step loop took the request first or a checkpoint is being written (the
// deadline then waits for its end, so no .tmp is left). The flag and the deadline are the
// process-wide state a signal handler needs.
namespace meltdem {
void installInterruptHandler();
bool interruptRequested();
// The step loop stops for the request: the deadline no longer applies.
void interruptTaken();

// While one exists, the deadline does not cut the process (a checkpoint being written).
class UncutSection {
 public:
  UncutSection();
  ~UncutSection();
  UncutSection(const UncutSection&) = delete;
  UncutSection& operator=(const UncutSection&) = delete;
};
}  // namespace meltdem
