#pragma once
// Signals as the user meets them (docs/cli.md, "Signals"). PETSc's handler (which prints "Caught
// signal", calls MPI_Abort and exits 59) is replaced:
// - SIGPIPE (the reader of stdout went away, `| head`): the rest of the report is dropped quietly;
//   the run goes on, writes its outputs and exits as it would have.
// - SIGINT, SIGTERM, SIGHUP, SIGQUIT: this run's temporary files and lock files are removed, one
//   line goes to stderr and the process ends by that signal (shell status 128 + number), unless a
//   run loop has taken them over with catch_stop_signals (`dem run`: checkpoint and stop).
#include <csignal>
#include <string>

namespace stripes::io {

// Call once after SlepcInitialize.
void install_signal_handlers();

// From now on SIGINT/SIGTERM/SIGHUP/SIGQUIT set *flag instead; a second one while *flag is set
// ends the process as above (an impatient second Ctrl-C is not ignored).
void catch_stop_signals(volatile std::sig_atomic_t* flag);

// Whether a write to a closed pipe has happened (SIGPIPE seen).
bool pipe_closed();

// Paths a signal that ends the process removes first (temporary outputs, lock files). A handle
// of -1 means the table was full: the file is then only removed by its owner.
int remove_on_signal(const std::string& path);
void forget_on_signal(int handle);

// Flushes stdout and returns "" or the reason it could not be written (a full disk, a closed
// descriptor); a closed pipe is not an error.
std::string stdout_failure();

}  // namespace stripes::io
