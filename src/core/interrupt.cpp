#include "core/interrupt.hpp"

#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <initializer_list>

namespace meltdem {
namespace {
volatile std::sig_atomic_t gInterrupted = 0;
volatile std::sig_atomic_t gTaken = 0;
volatile std::sig_atomic_t gUncut = 0;
unsigned gGraceSeconds = 10;

void say(const char* text) {
  std::size_t n = 0;
  while (text[n]) ++n;
  const ssize_t ignored = ::write(STDERR_FILENO, text, n);
  (void)ignored;
}

extern "C" void onSignal(int) {
  if (!gInterrupted && !gTaken) ::alarm(gGraceSeconds);
  gInterrupted = 1;
}

extern "C" void onDeadline(int) {
  if (gTaken) return;
  if (gUncut > 0) {
    ::alarm(1);
    return;
  }
  say("error: interrupted by a signal in a phase that does not stop at a step (set-up, or one long step); "
      "no checkpoint was written: resume from an earlier one, or run again\n");
  ::_exit(2);
}

void handle(int sig, void (*fn)(int)) {
  struct sigaction sa {};
  sa.sa_handler = fn;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(sig, &sa, nullptr);
}
}  // namespace

void installInterruptHandler() {
  if (const char* g = std::getenv("MELTDEM_SIGNAL_GRACE_S")) {
    const long v = std::strtol(g, nullptr, 10);
    if (v >= 1 && v <= 86400) gGraceSeconds = static_cast<unsigned>(v);
  }
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) handle(sig, onSignal);
  handle(SIGALRM, onDeadline);
}

bool interruptRequested() { return gInterrupted != 0; }

void interruptTaken() {
  gTaken = 1;
  ::alarm(0);
}

UncutSection::UncutSection() { gUncut = gUncut + 1; }
UncutSection::~UncutSection() { gUncut = gUncut - 1; }
}  // namespace meltdem
