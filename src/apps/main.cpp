// stripes <command> <case.yaml> [-option value ...]
// The front end only dispatches: it loads the case into the options database, runs the command and
// turns errors into one line and an exit status (2: bad input, 3: no solution for this input, 4: an
// internal failure: a library or the system failed).
#include <petscsnes.h>
#include <slepceps.h>
#include <slepcsys.h>

#include <cctype>
#include <cstdio>
#include <unistd.h>
#include <fcntl.h>
#include <cstring>
#include <cerrno>
#include <array>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "stripes/io/case.hpp"
#include "stripes/io/error.hpp"
#include "stripes/io/files.hpp"
#include "stripes/io/options.hpp"
#include "stripes/io/petsc.hpp"
#include "stripes/io/signals.hpp"

namespace stripes {
const char* version();
const char* git_revision();
}  // namespace stripes

using stripes::apps::Command;
using stripes::apps::registry;

namespace {

void usage(std::FILE* out) {
  std::fprintf(out, "stripes %s (%s): linear stability of longitudinal stripes in dense granular flow\n\n",
               stripes::version(), stripes::git_revision());
  std::fprintf(out, "usage: stripes <command> <case.yaml> [-option value ...]\n");
  std::fprintf(out, "       stripes <command> [<case.yaml>] -help   the command's options: units, defaults, values\n");
  std::fprintf(out, "       stripes <command> [<case.yaml>] -help petsc   the same, then PETSc's own options\n");
  std::fprintf(out, "       stripes <command> <case.yaml> -dry_run   every option's value and source; no work\n\n");
  std::fprintf(out, "commands:\n");
  for (const Command* c : registry()) std::fprintf(out, "  %-18s %s\n", c->name.c_str(), c->summary.c_str());
  std::fprintf(out, "\nValues: case file < $PETSC_OPTIONS < command line; PETSc's .petscrc files are not read.\n");
  std::fprintf(out, "Exit status: 0 success, 2 bad input, 3 no solution exists for this input, 4 internal failure.\n");
}

// Commands named "<group> <sub>" (dem base, bench accuracy, ...) form a group.
std::vector<const Command*> group_members(const std::string& group) {
  std::vector<const Command*> m;
  for (const Command* c : registry())
    if (c->name.rfind(group + " ", 0) == 0) m.push_back(c);
  return m;
}

void group_usage(std::FILE* out, const std::string& group) {
  std::fprintf(out, "usage: stripes %s <subcommand> <case.yaml> [-option value ...]\n\nsubcommands:\n", group.c_str());
  for (const Command* c : group_members(group)) std::fprintf(out, "  %-18s %s\n", c->name.c_str(), c->summary.c_str());
}

// `-help petsc`: after ours, the options of the PETSc/SLEPc solvers a command may set up (their
// keys take the command's prefix, e.g. -base_snes_rtol), printed by PETSc itself.
void print_petsc_help(MPI_Comm comm) {
  PetscOptionsSetValue(nullptr, "-help", nullptr);
  PetscPrintf(comm, "\nPETSc and SLEPc solver options (prefix them as docs/cli.md says):\n");
  SNES snes;
  if (!SNESCreate(comm, &snes)) {
    SNESSetFromOptions(snes);
    SNESDestroy(&snes);
  }
  EPS eps;
  if (!EPSCreate(comm, &eps)) {
    EPSSetFromOptions(eps);
    EPSDestroy(&eps);
  }
}

bool is_help_word(const std::string& a) { return a == "--help" || a == "-h" || a == "-help" || a == "help"; }

const Command* find_command(int argc, char** argv, int* consumed) {
  if (argc > 2) {
    const std::string two = std::string(argv[1]) + " " + argv[2];
    for (const Command* c : registry())
      if (c->name == two) return *consumed = 2, c;
  }
  for (const Command* c : registry())
    if (c->name == argv[1]) return *consumed = 1, c;
  return nullptr;
}

std::string default_output(const std::string& case_file, const std::string& command) {
  std::string stem = case_file.empty() ? "stripes" : std::filesystem::path(case_file).stem().string();
  std::string cmd = command;
  for (char& ch : cmd)
    if (ch == ' ') ch = '_';
  return "out/" + stem + "_" + cmd + ".h5";
}

// Whether a file exists and when it was last written: a run that fails removes the outputs it wrote.
using Stamp = std::pair<bool, std::filesystem::file_time_type>;
Stamp stamp(const std::string& path) {
  std::error_code ec;
  if (path.empty() || !std::filesystem::is_regular_file(path, ec)) return {};
  return {true, std::filesystem::last_write_time(path, ec)};
}

// An output path must be writable before any work is done: not a directory, and its folder must
// exist (a mistyped folder is refused rather than created; only the default out/ is made) and
// accept a new file (checked by creating and removing one).
void check_writable(const std::string& key, const std::string& path, bool is_default) {
  namespace fs = std::filesystem;
  if (path.empty()) return;
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw stripes::io::InputError("option " + key + ": value '" + path + "' is a directory; expected a file path");
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  if (is_default) fs::create_directories(dir, ec);
  if (!fs::is_directory(dir, ec))
    throw stripes::io::InputError("option " + key + ": value '" + path + "': folder '" + dir.string() +
                                  "' does not exist; expected a path in an existing folder");
  const fs::path probe = dir / (".stripes-probe-" + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0)
    throw stripes::io::InputError("option " + key + ": value '" + path + "': cannot create a file in '" + dir.string() +
                                  "' (" + std::strerror(errno) + "); expected a writable location");
  ::close(fd);
  fs::remove(probe, ec);
}

// The words of the command line after the command: its case file, our own flags (-help, also
// --help and -h, `-help petsc` adds PETSc's own text; -dry_run) and the rest, for PETSc.
struct Invocation {
  const Command* cmd = nullptr;
  std::string case_file;
  bool help = false, help_petsc = false, dry_run = false;
  std::vector<char*> rest;
};

// No command found where a group's name was given: its usage (stdout when asked for), else the
// error; the exit status.
int group_without_command(int argc, char** argv, const std::string& first) {
  if (argc > 2 && is_help_word(argv[2])) {
    group_usage(stdout, first);
    return 0;
  }
  if (argc > 2) {
    std::string list;
    for (const Command* c : group_members(first)) list += (list.empty() ? "" : ", ") + c->name.substr(first.size() + 1);
    std::fprintf(stderr, "stripes: error: unknown subcommand '%s %s'; `stripes %s` has: %s\n", argv[1], argv[2],
                 argv[1], list.c_str());
  } else {
    group_usage(stderr, first);
  }
  return stripes::io::kExitInput;
}

// The command named by argv[1] (and argv[2]) into inv; otherwise the exit status of the answer
// given instead (usage, version, an unknown command); -1 when a command was found.
int find_invocation(int argc, char** argv, Invocation& inv, int* consumed) {
  if (argc < 2) {
    usage(stderr);
    return stripes::io::kExitInput;
  }
  const std::string first = argv[1];
  if (is_help_word(first)) {
    usage(stdout);
    return 0;
  }
  if (first == "--version") {
    std::printf("stripes %s (%s)\n", stripes::version(), stripes::git_revision());
    return 0;
  }
  inv.cmd = find_command(argc, argv, consumed);
  if (!inv.cmd && !group_members(first).empty()) return group_without_command(argc, argv, first);
  if (!inv.cmd) {
    std::fprintf(stderr, "stripes: error: unknown command '%s'; `stripes --help` lists the commands\n", argv[1]);
    return stripes::io::kExitInput;
  }
  return -1;
}

void split_arguments(int argc, char** argv, int next, Invocation& inv) {
  if (next < argc && argv[next][0] != '-') inv.case_file = argv[next++];
  for (int i = next; i < argc; ++i) {
    const std::string a = argv[i];
    if (is_help_word(a) && a != "help") {  // a bare word after the command is a case file's name
      inv.help = true;
      if (i + 1 < argc && std::string(argv[i + 1]) == "petsc") inv.help_petsc = true, ++i;
    } else if (a == "-dry_run") {
      inv.dry_run = true;
    } else {
      inv.rest.push_back(argv[i]);
    }
  }
}

// After the case file only options, each with at most one value: a stray word (a second case
// file, `-flow_theta 30 35`) would otherwise be ignored silently. False (and the error printed) on one.
bool only_options(const std::vector<char*>& rest) {
  auto is_option = [](const char* a) { return a[0] == '-' && std::isalpha(static_cast<unsigned char>(a[1])); };
  for (std::size_t i = 0; i < rest.size(); ++i) {
    if (is_option(rest[i])) {
      if (i + 1 < rest.size() && !is_option(rest[i + 1])) ++i;
      continue;
    }
    std::fprintf(stderr, "stripes: error: unexpected argument '%s' (after the case file only -option [value] pairs)\n",
                 rest[i]);
    return false;
  }
  return true;
}

stripes::apps::Context make_context(const Invocation& inv) {
  stripes::apps::Context ctx;
  ctx.command = inv.cmd->name;
  ctx.case_file = inv.case_file;
  ctx.owned = inv.cmd->owned();
  MPI_Comm_rank(ctx.comm, &ctx.rank);
  MPI_Comm_size(ctx.comm, &ctx.size);
  stripes::io::set_help_requested(inv.help);
  ctx.help = inv.help || inv.dry_run;
  ctx.dry_run = inv.dry_run && !inv.help;
  if (inv.help && ctx.rank == 0)
    std::printf("stripes %s: %s\nusage: stripes %s <case.yaml> [-option value ...]   (docs/cli.md)\n", inv.cmd->name.c_str(),
                inv.cmd->summary.c_str(), inv.cmd->name.c_str());
  return ctx;
}

// -output and -csv: read, and refused where one would replace an input or the other output.
void read_output_paths(stripes::apps::Context& ctx, const Command* cmd, const std::string& case_file) {
  stripes::io::Options o(ctx.comm, "", "Output");
  if (cmd->outputs != stripes::apps::Outputs::none)
    ctx.output_path = o.string("-output", "HDF5 result file", default_output(case_file, cmd->name));
  if (cmd->outputs == stripes::apps::Outputs::h5_csv)
    ctx.csv_path = o.string("-csv", "also write the headline numbers to this CSV file (with a header)", "");
  o.end();
  // An output must never replace an input, nor another output of the same run.
  namespace fs = std::filesystem;
  auto same = [](const std::string& a, const std::string& b) {
    std::error_code e1, e2;
    return !a.empty() && !b.empty() && fs::weakly_canonical(a, e1) == fs::weakly_canonical(b, e2) && !e1 && !e2;
  };
  if (same(ctx.output_path, case_file))
    throw stripes::io::InputError("option -output: value '" + ctx.output_path + "' is the case file; expected another path");
  if (same(ctx.csv_path, case_file))
    throw stripes::io::InputError("option -csv: value '" + ctx.csv_path + "' is the case file; expected another path");
  if (same(ctx.csv_path, ctx.output_path))
    throw stripes::io::InputError("option -csv: value '" + ctx.csv_path + "' is also the -output file; expected another path");
}

// What a run must undo when it fails: the outputs' state before it, and the locks it holds.
struct RunGuard {
  std::array<Stamp, 2> before{};
  bool started = false;  // outputs are only ever removed after the command itself ran
  std::unique_ptr<stripes::io::OutputLock> locks[2];
};

void claim_outputs(const stripes::apps::Context& ctx, const Command* cmd, const std::string& case_file, RunGuard& g) {
  check_writable("-output", ctx.output_path, ctx.output_path == default_output(case_file, cmd->name));
  check_writable("-csv", ctx.csv_path, false);
  // one run per output: a second is refused at once instead of racing for the same files
  if (ctx.rank == 0)
    for (int i = 0; i < 2; ++i) {
      const std::string& p = i == 0 ? ctx.output_path : ctx.csv_path;
      if (!p.empty()) g.locks[i] = std::make_unique<stripes::io::OutputLock>(p);
    }
}

// The command itself, from loading its case to the check of the standard output; throws.
int run_command(stripes::apps::Context& ctx, const Invocation& inv, int* pargc, char*** pa, RunGuard& g) {
  const Command* cmd = inv.cmd;
  const std::string& case_file = inv.case_file;
  // a result file (`dem stripes run.h5`) is read by the command itself, not loaded as a case
  const bool result_file = cmd->reads_result && case_file.size() > 3 && case_file.ends_with(".h5");
  if (case_file.empty() && !inv.help)
    throw stripes::io::InputError("no case file given; usage: stripes " + cmd->name +
                                  " <case.yaml> [-option value ...]");
  if (!result_file) stripes::io::load_case(case_file, pargc, pa);
  read_output_paths(ctx, cmd, case_file);
  if (!ctx.help) claim_outputs(ctx, cmd, case_file, g);  // a dry run writes nothing, not even a folder
  g.before = {stamp(ctx.output_path), stamp(ctx.csv_path)};
  g.started = true;
  const int rc = cmd->run(ctx);
  if (rc == 0 && inv.help_petsc) print_petsc_help(ctx.comm);
  if (rc == 0 && ctx.dry_run && ctx.rank == 0) {
    ctx.check_options(true);
    std::printf("resolved case of `stripes %s%s%s` (nothing computed, nothing written):\n%s", cmd->name.c_str(),
                case_file.empty() ? "" : " ", case_file.c_str(), stripes::io::resolved_options().c_str());
  }
  // the report on stdout is an output too: a full disk there fails the run (a closed pipe does not)
  const std::string lost = ctx.rank == 0 ? stripes::io::stdout_failure() : "";
  if (!lost.empty()) throw stripes::io::InternalError("cannot write the standard output (" + lost + ")");
  return rc;
}

// run_command with its errors turned into one line and an exit status.
int run_reporting(stripes::apps::Context& ctx, const Invocation& inv, int* pargc, char*** pa, RunGuard& g) {
  try {
    return run_command(ctx, inv, pargc, pa, g);
  } catch (const stripes::io::InputError& e) {
    if (ctx.rank == 0) std::fprintf(stderr, "stripes: error: %s\n", e.what());
    return stripes::io::kExitInput;
  } catch (const stripes::io::NoSolution& e) {
    if (ctx.rank == 0) std::fprintf(stderr, "stripes: %s\n", e.what());
    return stripes::io::kExitNoSolution;
  } catch (const std::domain_error& e) {
    // a law evaluated outside its domain (a table past its end) where no check came first: the
    // input does not cover what it asks for
    if (ctx.rank == 0) std::fprintf(stderr, "stripes: error: %s\n", e.what());
    return stripes::io::kExitInput;
  } catch (const std::bad_alloc&) {
    if (ctx.rank == 0) std::fprintf(stderr, "stripes: error: out of memory\n");
    return stripes::io::kExitInternal;
  } catch (const std::exception& e) {
    if (ctx.rank == 0) std::fprintf(stderr, "stripes: error: %s\n", e.what());
    return stripes::io::kExitInternal;
  }
}

// A failed run leaves none of the outputs it wrote (`dem run` excepted: what a stopped or
// exploded run wrote is its diagnosis, and its checkpoint is what resumes it).
void remove_failed_outputs(const stripes::apps::Context& ctx, const RunGuard& g) {
  const std::string paths[2] = {ctx.output_path, ctx.csv_path};
  for (int i = 0; i < 2; ++i)
    if (!paths[i].empty() && stamp(paths[i]) != g.before[i] && stamp(paths[i]) != Stamp{}) {
      std::error_code ec;
      std::filesystem::remove(paths[i], ec);
    }
}

}  // namespace

int main(int argc, char** argv) {
  Invocation inv;
  int consumed = 0;
  if (const int rc = find_invocation(argc, argv, inv, &consumed); rc >= 0) return rc;
  split_arguments(argc, argv, 1 + consumed, inv);
  if (!only_options(inv.rest)) return stripes::io::kExitInput;

  std::vector<char*> pargv = {argv[0], const_cast<char*>(stripes::io::skip_petsc_option_files())};
  pargv.insert(pargv.end(), inv.rest.begin(), inv.rest.end());
  pargv.push_back(nullptr);
  int pargc = static_cast<int>(pargv.size()) - 1;
  char** pa = pargv.data();
  const std::string help_text = "stripes " + inv.cmd->name + ": " + inv.cmd->summary + "\n";
  if (SlepcInitialize(&pargc, &pa, nullptr, help_text.c_str())) return stripes::io::kExitInternal;
  stripes::io::install_petsc_error_handler();
  stripes::io::install_signal_handlers();

  stripes::apps::Context ctx = make_context(inv);
  RunGuard guard;
  int rc = run_reporting(ctx, inv, &pargc, &pa, guard);
  if (guard.started && rc != 0 && ctx.rank == 0 && inv.cmd->name != "dem run") remove_failed_outputs(ctx, guard);
  guard.locks[0].reset(), guard.locks[1].reset();
  SlepcFinalize();
  if (ctx.rank == 0) {
    const std::string lost = stripes::io::stdout_failure();  // what PETSc printed at the end (-log_view)
    if (!lost.empty() && rc == 0) {
      std::fprintf(stderr, "stripes: error: cannot write the standard output (%s)\n", lost.c_str());
      rc = stripes::io::kExitInternal;
    }
  }
  return rc;
}
