#pragma once

// What SIGINT, SIGTERM and SIGUSR1 do to a maxinfo command. By default (no graceful stop)
// the handler removes the temporary files that AtomicFile has open, then lets the signal end
// the process as it would have. A loop that can stop at a safe point (deep training, which
// checkpoints at the next episode end) asks for a graceful stop instead: the first signal is
// only recorded, and the loop polls stop_signal(); a second SIGINT or SIGTERM ends it at once.

#include <filesystem>

namespace maxinfo::core {

// Installs the handlers (once per process; later calls do nothing). Call it from the main
// thread before starting others: the handler runs on an alternate stack of that thread, so it
// never writes at the stack pointer of the code it interrupts.
void install_signal_handlers();

// Blocks SIGINT, SIGTERM and SIGUSR1 in the calling thread: every thread that computes, other
// than the main one, calls it first, so a signal is only ever handled on the main thread's
// alternate stack (docs/reliability.md, "Signals during training").
void block_stop_signals_in_this_thread();

// While a GracefulStop lives, the first signal is recorded instead of ending the process.
class GracefulStop {
 public:
  // Asks for a graceful stop while this object lives (nestable: the live ones are counted).
  GracefulStop();
  GracefulStop(const GracefulStop&) = delete;
  GracefulStop& operator=(const GracefulStop&) = delete;
  // Ends this request; once none is alive, a signal ends the process again.
  ~GracefulStop();
};

// The signal that asked for a stop (SIGINT, SIGTERM, SIGUSR1), or 0 while none has.
int stop_signal();

// Forgets a recorded stop, for a process that goes on after handling one (a test, a REPL).
void clear_stop_signal();

// Registers a temporary file for removal if a signal ends the process; returns its slot (or
// -1 when every slot is taken: the file is then only left behind by a kill).
int register_temporary(const std::filesystem::path& path);
// Forgets a slot from register_temporary (after the file was renamed or removed).
void unregister_temporary(int slot);

}  // namespace maxinfo::core
