// The handler of the stop signals (coupling/stop_signals.h says which and why) for fix checkpoint `signals yes`.
// It only records the signal; the run acts on it at its next poll step.
#ifndef DSPILE_STOP_SIGNAL_HANDLER_H
#define DSPILE_STOP_SIGNAL_HANDLER_H

namespace dspile {

class StopSignalHandler {
 public:
  // Installs the handler for the stop signals (the first holder) and keeps the handlers it replaces; the last
  // holder's release puts them back. SIGINT is caught once: a second Ctrl-C kills the process as usual.
  static void hold();
  static void release();
  // The last stop signal caught since the first hold (0: none)
  static int caught();
};

}  // namespace dspile

#endif
