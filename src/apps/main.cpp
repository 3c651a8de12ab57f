// stripes <command> <case.yaml> [-option value ...]
// The front end only dispatches: it loads the case into the options database, runs the command and
// turns errors into one line and an exit status (2: bad input, 3: no solution for this input).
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
#include <string>
#include <vector>

#include "command.hpp"
#include "stripes/io/case.hpp"
#include "stripes/io/error.hpp"
#include "stripes/io/options.hpp"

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
  std::fprintf(out, "       stripes <command> -help      lists the command's options, units and defaults\n\n");
  std::fprintf(out, "commands:\n");
  for (const Command* c : registry()) std::fprintf(out, "  %-18s %s\n", c->name.c_str(), c->summary.c_str());
  std::fprintf(out, "\nExit status: 0 success, 2 bad input, 3 no solution exists for this input.\n");
}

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

// An output path must be writable before any work is done: not a directory, and its folder (made
// if missing) must accept a new file (checked by creating and removing one).
void check_writable(const std::string& key, const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) return;
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw stripes::io::InputError("option " + key + ": value '" + path + "' is a directory; expected a file path");
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  fs::create_directories(dir, ec);
  const fs::path probe = dir / (".stripes-probe-" + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0)
    throw stripes::io::InputError("option " + key + ": value '" + path + "': cannot create a file in '" + dir.string() +
                                  "' (" + std::strerror(errno) + "); expected a writable location");
  ::close(fd);
  fs::remove(probe, ec);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return stripes::io::kExitInput;
  }
  const std::string first = argv[1];
  if (first == "--help" || first == "-h" || first == "-help" || first == "help") {
    usage(stdout);
    return 0;
  }
  if (first == "--version") {
    std::printf("stripes %s (%s)\n", stripes::version(), stripes::git_revision());
    return 0;
  }
  int consumed = 0;
  const Command* cmd = find_command(argc, argv, &consumed);
  if (!cmd) {
    std::fprintf(stderr, "stripes: error: unknown command '%s'; `stripes --help` lists the commands\n", argv[1]);
    return stripes::io::kExitInput;
  }
  int next = 1 + consumed;
  std::string case_file;
  if (next < argc && argv[next][0] != '-') case_file = argv[next++];
  // After the case file only options, each with at most one value: a stray word (a second case
  // file, `-flow_theta 30 35`) would otherwise be ignored silently.
  {
    auto is_option = [](const char* a) { return a[0] == '-' && std::isalpha(static_cast<unsigned char>(a[1])); };
    for (int i = next; i < argc; ++i) {
      if (is_option(argv[i])) {
        if (i + 1 < argc && !is_option(argv[i + 1])) ++i;
        continue;
      }
      std::fprintf(stderr, "stripes: error: unexpected argument '%s' (after the case file only -option [value] pairs)\n",
                   argv[i]);
      return stripes::io::kExitInput;
    }
  }

  std::vector<char*> pargv = {argv[0]};
  for (int i = next; i < argc; ++i) pargv.push_back(argv[i]);
  pargv.push_back(nullptr);
  int pargc = static_cast<int>(pargv.size()) - 1;
  char** pa = pargv.data();
  const std::string help = "stripes " + cmd->name + ": " + cmd->summary + "\n";
  if (SlepcInitialize(&pargc, &pa, nullptr, help.c_str())) return 1;

  stripes::apps::Context ctx;
  ctx.command = cmd->name;
  ctx.case_file = case_file;
  ctx.owned = cmd->prefixes;
  ctx.owned.push_back("output");
  ctx.owned.push_back("csv");
  MPI_Comm_rank(ctx.comm, &ctx.rank);
  MPI_Comm_size(ctx.comm, &ctx.size);
  ctx.help = stripes::io::help_requested();

  int rc = 0;
  std::array<Stamp, 2> before{};
  bool started = false;  // outputs are only ever removed after the command itself ran
  try {
    // a result file (`dem stripes run.h5`) is read by the command itself, not loaded as a case
    const bool result_file = cmd->reads_result && case_file.size() > 3 && case_file.ends_with(".h5");
    if (!case_file.empty() && !result_file)
      stripes::io::load_case(case_file, &pargc, &pa);
    else if (case_file.empty() && !ctx.help)
      throw stripes::io::InputError("no case file given; usage: stripes " + cmd->name +
                                    " <case.yaml> [-option value ...]");
    {
      stripes::io::Options o(ctx.comm, "", "Output");
      ctx.output_path = o.string("-output", "HDF5 result file", default_output(case_file, cmd->name));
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
    if (!ctx.help) {
      check_writable("-output", ctx.output_path);
      check_writable("-csv", ctx.csv_path);
    }
    before = {stamp(ctx.output_path), stamp(ctx.csv_path)};
    started = true;
    rc = cmd->run(ctx);
  } catch (const stripes::io::InputError& e) {
    if (ctx.rank == 0) std::fprintf(stderr, "stripes: error: %s\n", e.what());
    rc = stripes::io::kExitInput;
  } catch (const stripes::io::NoSolution& e) {
    if (ctx.rank == 0) std::fprintf(stderr, "stripes: %s\n", e.what());
    rc = stripes::io::kExitNoSolution;
  } catch (const std::exception& e) {
    if (ctx.rank == 0) std::fprintf(stderr, "stripes: error: %s\n", e.what());
    rc = 1;
  }
  // A failed run leaves none of the outputs it wrote (`dem run` excepted: what a stopped or
  // exploded run wrote is its diagnosis, and its checkpoint is what resumes it).
  if (started && rc != 0 && ctx.rank == 0 && cmd->name != "dem run") {
    const std::string paths[2] = {ctx.output_path, ctx.csv_path};
    for (int i = 0; i < 2; ++i)
      if (!paths[i].empty() && stamp(paths[i]) != before[i] && stamp(paths[i]) != Stamp{}) {
        std::error_code ec;
        std::filesystem::remove(paths[i], ec);
      }
  }
  SlepcFinalize();
  return rc;
}
