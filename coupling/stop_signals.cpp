// The stop signals of a coupled run (stop_signals.h).
#include "stop_signals.h"

#include <csignal>

namespace dspile::coupling {

const std::array<int, 4> &stop_signals() {
  static const std::array<int, 4> signals = {SIGTERM, SIGINT, SIGUSR1, SIGXCPU};
  return signals;
}

const char *stop_signal_name(int signo) {
  switch (signo) {
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGUSR1: return "SIGUSR1";
    case SIGXCPU: return "SIGXCPU";
    default: return "a signal";
  }
}

void ignore_stop_signals() {
  for (int signo : stop_signals()) std::signal(signo, SIG_IGN);
}

void default_stop_signals() {
  for (int signo : stop_signals()) std::signal(signo, SIG_DFL);
}

}  // namespace dspile::coupling
