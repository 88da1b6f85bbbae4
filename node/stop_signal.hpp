// SIGINT/SIGTERM handling of the distributed processes: the handler only
// records the signal; the slot loop polls stopSignal() between waits and ends
// the run cleanly (every per-slot file is flushed row by row anyway).
#pragma once

namespace ugv {

/// Installs the recording handler for SIGINT and SIGTERM.
void installStopHandlers();
/// The signal received since installStopHandlers(), or 0.
int stopSignal();

}  // namespace ugv
