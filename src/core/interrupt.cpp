#include "core/interrupt.hpp"

#include <csignal>

namespace meltdem {
namespace {
volatile std::sig_atomic_t gInterrupted = 0;
extern "C" void onSignal(int) { gInterrupted = 1; }
}  // namespace

void installInterruptHandler() {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
}

bool interruptRequested() { return gInterrupted != 0; }
}  // namespace meltdem
