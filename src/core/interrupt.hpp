#pragma once
// SIGINT/SIGTERM as a request, not a kill: the handler only sets a flag, which the step
// loop reduces over all ranks so every rank stops at the same step (after writing a final
// checkpoint). The flag is the one piece of process-wide state, as a signal handler needs.
namespace meltdem {
void installInterruptHandler();
bool interruptRequested();
}  // namespace meltdem
