#pragma once
// Cases: one YAML document, parsed with yaml-cpp, fed to the PETSc options database. Nested keys
// become prefixed options (`flow: {theta: 30}` is `-flow_theta 30`), a list of scalars becomes a
// comma-joined value (`mu_range: [0, 3]` is `-rheology_mu_range 0,3`).
//
// Layers, each overriding the one before: case file < $PETSC_OPTIONS < command line. PETSc's own
// option files (~/.petscrc, ./.petscrc, ./petscrc) are never read: a file nobody sees must not
// change a case. Every value set keeps the layer it came from (provenance, -dry_run).
#include <string>
#include <vector>

namespace stripes::io {

// One option a case file sets, and where.
struct CaseEntry {
  std::string option;  // without the dash: "flow_theta"
  std::string value;
  int line = 0, column = 0;  // 1-based
};

// Parses a case file. Throws InputError ("case file 'x.yaml' line 3 column 3: duplicate key
// 'theta' in section 'flow' (first at line 2)") for a missing, unreadable, empty file, a directory,
// a syntax error, more than one document, a duplicate key or section (PETSc names are
// case-insensitive, so `Theta` and `theta` are one key), or a value that is not a scalar or a
// list of scalars.
std::vector<CaseEntry> parse_case(const std::string& path);

// The argument that keeps PETSc from reading its option files: the front end gives it to
// PetscInitialize, ahead of the user's options (a word, not a source: no layer records it).
const char* skip_petsc_option_files();

// Inserts the case file (path may be empty: no file), then re-inserts $PETSC_OPTIONS and argc/argv
// so that they win, recording the source of every value. Throws InputError as parse_case does, and
// for the side doors that would bypass this layering ($PETSC_OPTIONS_YAML, -options_file …).
void load_case(const std::string& path, int* argc, char*** argv);

// One option as set by a layer (the last layer that set it).
struct OptionSetting {
  std::string name;  // without the dash
  std::string value;
  std::string source;  // "case file 'x.yaml' line 3", "environment PETSC_OPTIONS", "command line"
};
// Every option any layer set, in the order first set.
const std::vector<OptionSetting>& option_settings();

// Where the value of option `name` (with or without dash) came from: "case file 'x.yaml' line 3",
// "environment PETSC_OPTIONS", "command line"; empty when nothing set it (the default holds).
std::string option_source(const std::string& name);

// Every option set by any layer, in the order first set: "-name value  (source)", one per line.
std::string option_sources();

// The resolved case (-dry_run): every option the command read (io::Options) with its value and
// source, then those a layer set that the command did not read, one per line.
std::string resolved_options();

// Throws InputError for the first option that nothing read and that belongs to one of `owned`
// (the prefixes the running command reads) or to none of `known_prefixes` (those of every command:
// a case can describe a whole study, so options of commands other than this one are left alone,
// but keys under no known prefix are typos). The caller passes both: the command registry
// (src/apps) is their one source. With solvers_pending, options of PETSc solver objects not yet
// set up (…snes_, eps_, st_, ksp_, pc_ …) are not judged.
void check_unused_options(const std::vector<std::string>& owned, const std::vector<std::string>& known_prefixes,
                          bool solvers_pending);

}  // namespace stripes::io
