// The stop signals' handler of fix checkpoint (stop_signal_handler.h).
#include "stop_signal_handler.h"

#include <signal.h>

#include <array>
#include <csignal>
#include <type_traits>

#include "stop_signals.h"

namespace dspile {

namespace {

constexpr std::size_t kCount =
    std::tuple_size<std::remove_reference_t<decltype(coupling::stop_signals())>>::value;
volatile std::sig_atomic_t g_caught = 0;
struct sigaction g_previous[kCount];
int g_holders = 0;

extern "C" void record_stop_signal(int signo) { g_caught = signo; }

}  // namespace

void StopSignalHandler::hold() {
  if (g_holders++ > 0) return;
  g_caught = 0;
  const auto &signals = coupling::stop_signals();
  for (std::size_t i = 0; i < kCount; ++i) {
    struct sigaction sa {};
    sa.sa_handler = record_stop_signal;
    sigemptyset(&sa.sa_mask);
    // SA_RESTART: a system call the signal interrupts (a write, a wait) goes on; SIGINT once only
    sa.sa_flags = SA_RESTART | (signals[i] == SIGINT ? SA_RESETHAND : 0);
    sigaction(signals[i], &sa, &g_previous[i]);
  }
}

void StopSignalHandler::release() {
  if (g_holders == 0 || --g_holders > 0) return;
  const auto &signals = coupling::stop_signals();
  for (std::size_t i = 0; i < kCount; ++i) sigaction(signals[i], &g_previous[i], nullptr);
}

int StopSignalHandler::caught() { return g_caught; }

}  // namespace dspile
