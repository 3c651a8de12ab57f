#pragma once
// Subcommands register themselves with a static Command object in their own file.
#include <petscsys.h>

#include <string>
#include <vector>

namespace stripes::apps {

struct Context {
  std::string command;    // e.g. "rheology", "dem run"
  std::string case_file;  // empty when none was given (only allowed with -help)
  MPI_Comm comm = PETSC_COMM_WORLD;
  int rank = 0, size = 1;
  std::vector<std::string> owned;  // option prefixes this command reads
  bool help = false;               // read (-help: and print) the options, then stop: -help and -dry_run
  bool dry_run = false;            // -dry_run: as help, but every option is judged; main lists them

  // Output paths from -output / -csv (defaults: out/<case stem>_<command>.h5, no CSV).
  std::string output_path;
  std::string csv_path;

  // Unknown keys under this command's prefixes (or under none) are errors; call once the command
  // has read its options (solvers_pending: solver objects still to be set up), and again before
  // writing results.
  void check_options(bool solvers_pending) const;
};

using Run = int (*)(Context&);

// What a command writes: -output (HDF5) and -csv are options only of the commands that write them.
enum class Outputs { none, h5, h5_csv };

struct Command {
  // reads_result: the positional argument may be a result file (.h5), not loaded as a case
  Command(std::string name, std::string summary, Run run, std::vector<std::string> prefixes,
          Outputs outputs = Outputs::h5, bool reads_result = false);
  std::string name, summary;
  Run run;
  std::vector<std::string> prefixes;
  Outputs outputs;
  bool reads_result = false;
  // The option prefixes the command reads: its own, and "output" / "csv" where it writes those.
  std::vector<std::string> owned() const;
};

const std::vector<const Command*>& registry();

// The option prefixes of every registered command (each Command::owned): a case file may hold the
// sections of any command; a key under none of them is a typo.
std::vector<std::string> known_prefixes();

// The positional argument of a command that reads a `dem run` output: an existing .h5 file, else
// io::InputError (exit 2).
void require_run_file(const std::string& path);

}  // namespace stripes::apps
