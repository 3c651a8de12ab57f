#pragma once
// The run loop of `stripes dem run`: time series, progress, atomic checkpoints with bitwise resume,
// snapshots, signal handling, explosion detection, and observers (coarse-graining hooks).
#include <csignal>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "stripes/dem/system.hpp"

namespace stripes::io {
class H5File;
}

namespace stripes::dem {

// Called every `every()` steps after the step completes (so sampling is part of the deterministic
// trajectory's schedule). An observer that accumulates (coarse-graining) saves its sums with each
// checkpoint and reloads them on resume, so an interrupted run accumulates exactly what an
// uninterrupted one does.
class Observer {
 public:
  virtual ~Observer() = default;
  virtual long every() const { return 1; }
  virtual bool needs_pair_forces() const { return false; }  // contact stresses need them
  virtual void sample(const System& s) = 0;
  virtual void save(io::H5File& f, const std::string& group) const {}
  virtual void load(const io::H5File& f, const std::string& group) {}
  virtual std::string name() const = 0;  // its checkpoint group: /observers/<name>
};

// One row of the time series.
struct Sample {
  double t, ke, ux, uy, uz, height, phi, max_overlap;
};

// Bulk measures of the flowing layer above the base top z_base: kinetic energy per grain, mean
// velocity, flow height h = 2 (z_cm - z_base) (exact for a uniform layer) and packing fraction
// phi = N (pi/6) / (Lx Ly h).
Sample measure(const System& s, double z_base);

struct RunConfig {
  long end_step = 0;            // run until this step
  long series_every = 100;      // steps between time-series rows
  long checkpoint_every = 0;    // steps between checkpoints (0: only at the end / on signal)
  long snapshot_every = 0;      // steps between snapshots (0: on SIGUSR1 only)
  double progress_seconds = 10; // wall seconds between progress lines (0: none)
  double overlap_warn = 0.01;   // [d] warn past this
  double overlap_fail = 0.1;    // [d] stop past this
  double z_base = 0;            // top of the base (flow height, "left through the base" test)
  std::string checkpoint_path;  // replaced atomically (tmp + rename)
  std::string snapshot_prefix;  // <prefix>_<step>.h5
  std::string provenance_command, provenance_case;
  int threads = 1;              // recorded in checkpoints (bitwise resume needs the same count)
  // What the trajectory and its series depend on, as (option, value) pairs ("-dem_n", "1500"): stored
  // with each checkpoint; resuming one written with another value is refused naming the option.
  std::vector<std::pair<std::string, std::string>> identity;
};

// Version of the checkpoint layout; a checkpoint of another version is not resumed.
inline constexpr long long kCheckpointFormat = 2;

struct RunResult {
  enum class End { done, signal, explosion } end = End::done;
  std::string message;
  long step = 0;
};

// Series kept with the run (written with every checkpoint, so resume truncates it correctly).
struct Series {
  std::vector<Sample> rows;
};

// The series as /series/* of an open file (checkpoints and `dem run`'s output).
void write_series(io::H5File& f, const Series& series);

// Runs s to cfg.end_step. Checkpoints carry the state, the series and observer sums.
RunResult run_loop(System& s, const RunConfig& cfg, Series& series, const std::vector<Observer*>& observers);

// Checkpoint I/O. write is atomic and durable; read returns false when the file does not exist and
// throws io::InputError (naming -dem_fresh) for a corrupt checkpoint, one of another format, or
// one whose cfg.identity differs from this run's.
void write_checkpoint(const std::string& path, const System& s, const Series& series,
                      const std::vector<Observer*>& observers, const RunConfig& cfg);
bool read_checkpoint(const std::string& path, const RunConfig& cfg, System& s, Series& series,
                     const std::vector<Observer*>& observers, int* threads_written);
void write_snapshot(const std::string& path, const System& s, const RunConfig& cfg);

// Signals. SIGUSR1 asks for a snapshot (install before anything long: its default ends the
// process). From install_stop_handlers on, SIGINT/SIGTERM/SIGHUP/SIGQUIT ask the loop to
// checkpoint and stop; before (set-up: reading the base, placing, the first list build) they end
// the process at once, as in every command (io/signals.hpp): there is nothing to save yet.
void install_snapshot_handler();
void install_stop_handlers();
extern volatile std::sig_atomic_t g_stop_requested, g_snapshot_requested;

}  // namespace stripes::dem
