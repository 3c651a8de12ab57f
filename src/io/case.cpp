#include "stripes/io/case.hpp"

#include <petscsys.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "stripes/io/error.hpp"
#include "stripes/io/options.hpp"

namespace stripes::io {
namespace {

bool starts_with(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Solver objects parse their own options when they are set up, after the command's own reading.
bool is_solver_option(const std::string& name) {
  static const std::vector<std::string> solver = {"snes_", "ksp_", "pc_", "eps_", "st_", "mat_", "bv_",
                                                  "ds_",   "rg_",  "fn_", "mg_",  "mat_mumps_"};
  for (const auto& s : solver)
    if (starts_with(name, s) || name.find("_" + s) != std::string::npos) return true;
  return false;
}

// PETSc's own run-time options that are legitimately never "used" by an object.
bool is_petsc_runtime_option(const std::string& name) {
  static const std::vector<std::string> runtime = {
      "help",       "options_left", "options_view", "log_view", "malloc", "info",     "options_monitor",
      "on_error_",  "no_signal_handler", "fp_trap", "skip_petscrc", "options_file", "check_pointer_intensity",
      "use_gpu_aware_mpi", "viewer_", "history", "memory_view", "objects_dump", "petsc_ci"};
  for (const auto& r : runtime)
    if (starts_with(name, r)) return true;
  return false;
}

// PETSc options that read values from elsewhere (another file, a YAML string) or rename what
// follows: each would bypass the case file's checks and the layering.
bool is_side_door(const std::string& name) {
  for (const char* s : {"options_file", "options_file_yaml", "options_string_yaml", "prefix_push", "prefix_pop"})
    if (lower(name) == s) return true;
  return false;
}

// A largest case file: a μ table of a few thousand points is kilobytes; megabytes are a wrong file.
constexpr std::uintmax_t kMaxCaseBytes = 16u << 20;

class CaseParser {
 public:
  explicit CaseParser(std::string path) : path_(std::move(path)) {}

  std::vector<CaseEntry> parse() {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::is_directory(path_, ec)) fail("is a directory; expected a YAML file");
    std::ifstream in(path_, std::ios::binary);
    if (!in) fail("cannot be read (no such file or no permission)");
    if (fs::is_regular_file(path_, ec) && fs::file_size(path_, ec) > kMaxCaseBytes)
      fail("is larger than " + std::to_string(kMaxCaseBytes >> 20) + " MiB; expected a YAML case file");
    std::ostringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    std::vector<YAML::Node> docs;
    try {
      docs = YAML::LoadAll(s);
    } catch (const YAML::Exception& e) {
      fail_at(e.mark, "malformed YAML (" + e.msg + ")");
    }
    if (docs.empty() || (docs.size() == 1 && docs[0].IsNull()))
      fail("is empty (no keys); expected a mapping of sections such as 'flow: {theta: 25}'");
    if (docs.size() > 1) {
      YAML::Mark m = docs[1].Mark();
      if (m.is_null() || docs[1].IsNull()) m.line = last_document_marker(s), m.column = 0;
      fail_at(m, "holds " + std::to_string(docs.size()) +
                     " YAML documents (one begins here); expected one mapping of sections");
    }
    if (!docs[0].IsMap())
      fail_at(docs[0].Mark(), "expected a mapping of sections (flow:, rheology:, ...) at the top level, found " +
                                  kind(docs[0]));
    walk(docs[0], "", "");
    return entries_;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw InputError("case file '" + path_ + "': " + what); }

  [[noreturn]] void fail_at(const YAML::Mark& m, const std::string& what) const {
    if (m.is_null()) fail(what);
    throw InputError("case file '" + path_ + "' line " + std::to_string(m.line + 1) + " column " +
                     std::to_string(m.column + 1) + ": " + what);
  }

  static std::string kind(const YAML::Node& n) {
    switch (n.Type()) {
      case YAML::NodeType::Scalar: return "a scalar";
      case YAML::NodeType::Sequence: return "a list";
      case YAML::NodeType::Map: return "a mapping";
      default: return "nothing";
    }
  }

  // 0-based line of the last "---" (a null document has no mark of its own).
  static int last_document_marker(const std::string& s) {
    int line = 0, found = -1;
    std::istringstream in(s);
    for (std::string l; std::getline(in, l); ++line)
      if (starts_with(l, "---")) found = line;
    return found;
  }

  static std::string in_section(const std::string& section) {
    return section.empty() ? std::string() : " in section '" + section + "'";
  }

  void walk(const YAML::Node& map, const std::string& prefix, const std::string& section) {
    std::map<std::string, int> seen;  // key (lower case, PETSc compares names so) -> line
    for (const auto& kv : map) {
      const YAML::Node k = kv.first, v = kv.second;
      if (!k.IsScalar()) fail_at(k.Mark(), "a key must be a word, found " + kind(k) + in_section(section));
      const std::string key = k.Scalar();
      const bool valid = !key.empty() && key.size() <= 200 && std::isalnum(static_cast<unsigned char>(key[0])) &&
                         std::all_of(key.begin(), key.end(), [](char c) {
                           return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
                         });
      if (!valid)
        fail_at(k.Mark(), "key '" + key.substr(0, 60) + "'" + in_section(section) +
                              " is not an option name (letters, digits and '_', at most 200 characters)");
      const std::string what = (v.IsMap() ? "section '" : "key '") + key + "'" + in_section(section);
      const auto [first, fresh] = seen.emplace(lower(key), k.Mark().line + 1);
      if (!fresh) fail_at(k.Mark(), "duplicate " + what + " (first at line " + std::to_string(first->second) + ")");
      const std::string name = prefix + key;
      const std::string sub = section.empty() ? key : section + "." + key;
      if (v.IsMap()) {
        walk(v, name + "_", sub);
        continue;
      }
      std::string value;
      if (v.IsScalar()) {
        value = v.Scalar();
      } else if (v.IsSequence()) {
        if (v.size() == 0) fail_at(k.Mark(), what + " is an empty list; expected at least one value");
        for (std::size_t i = 0; i < v.size(); ++i) {
          const YAML::Node& e = v[i];
          if (!e.IsScalar()) fail_at(e.Mark(), what + ": a list entry must be a number or a word, found " + kind(e));
          if (e.Scalar().find(',') != std::string::npos)
            fail_at(e.Mark(), what + ": a list entry holds a comma ('" + e.Scalar() + "')");
          value += (i ? "," : "") + e.Scalar();
        }
      } else {
        fail_at(k.Mark(), what + " has no value");
      }
      if (prefix.empty() && (is_petsc_runtime_option(lower(key)) || is_side_door(key)))
        fail_at(k.Mark(), "key '" + key + "' is a PETSc run-time option, not a case value; give it on the command line");
      const auto [prev, unique] = names_.emplace(lower(name), k.Mark().line + 1);
      if (!unique)
        fail_at(k.Mark(), what + " sets -" + name + " again (first at line " + std::to_string(prev->second) + ")");
      entries_.push_back({name, value, k.Mark().line + 1, k.Mark().column + 1});
    }
  }

  std::string path_;
  std::vector<CaseEntry> entries_;
  std::map<std::string, int> names_;  // option (lower case) -> line: `flow_theta:` and `flow: {theta:}` collide
};

// Every option any layer set, in the order first set; a later layer replaces value and source.
std::vector<OptionSetting>& sources() {
  static std::vector<OptionSetting> s;
  return s;
}

void record(const std::string& name, const std::string& value, const std::string& source) {
  auto& s = sources();
  const std::string key = lower(name);
  for (auto& e : s)
    if (lower(e.name) == key) {
      e = {name, value, source};
      return;
    }
  s.push_back({name, value, source});
}

bool is_key(const std::string& a) {
  return a.size() > 1 && a[0] == '-' && std::isalpha(static_cast<unsigned char>(a[1]));
}

// Options of a token list as PETSc's own insertion reads them: a key, then its value unless the
// next token is a key too.
std::vector<std::pair<std::string, std::string>> option_pairs(const std::vector<std::string>& tokens) {
  std::vector<std::pair<std::string, std::string>> out;
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    if (!is_key(tokens[i])) continue;
    const std::string name = tokens[i].substr(1);
    std::string value;
    if (i + 1 < tokens.size() && !is_key(tokens[i + 1])) value = tokens[++i];
    out.emplace_back(name, value);
  }
  return out;
}

std::vector<std::string> words(const char* s) {
  std::vector<std::string> w;
  std::istringstream in(s ? s : "");
  for (std::string t; in >> t;) w.push_back(t);
  return w;
}

void refuse_side_doors(const std::vector<std::pair<std::string, std::string>>& opts, const std::string& where) {
  for (const auto& [name, value] : opts)
    if (is_side_door(name))
      throw InputError("option -" + name + " (" + where +
                       ") is not accepted: values come from the case file, the environment and the command line only");
}

}  // namespace

std::vector<CaseEntry> parse_case(const std::string& path) { return CaseParser(path).parse(); }

const std::vector<OptionSetting>& option_settings() { return sources(); }

const char* skip_petsc_option_files() {
  // As an argument, not PetscOptionsSetValue before PetscInitialize: PETSc 3.18 re-reads a
  // "precedent" option set so from freed memory when the options are inserted again.
  static char arg[] = "-skip_petscrc";
  return arg;
}

void load_case(const std::string& path, int* argc, char*** argv) {
  if (const char* y = std::getenv("PETSC_OPTIONS_YAML"); y && *y)
    throw InputError("environment variable PETSC_OPTIONS_YAML is not read by stripes (it would override the case "
                     "file); put its values in the case file, PETSC_OPTIONS or on the command line");
  const auto env = option_pairs(words(std::getenv("PETSC_OPTIONS")));
  std::vector<std::string> args;
  std::vector<char*> user_args;  // the command line without the word the front end added
  for (int i = 1; i < *argc; ++i)
    if (std::string((*argv)[i]) != skip_petsc_option_files()) {
      args.emplace_back((*argv)[i]);
      user_args.push_back((*argv)[i]);
    }
  const auto cli = option_pairs(args);
  refuse_side_doors(env, "in PETSC_OPTIONS");
  refuse_side_doors(cli, "on the command line");

  if (!path.empty()) {
    PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
    for (const CaseEntry& e : parse_case(path)) {
      if (PetscOptionsSetValue(nullptr, ("-" + e.option).c_str(), e.value.c_str())) {
        PetscPopErrorHandler();
        throw InputError("case file '" + path + "' line " + std::to_string(e.line) + ": cannot set -" + e.option +
                         ": PETSc's options database holds at most 512 options in all (PETSc 3.18); this is option " +
                         std::to_string(sources().size() + 1) + " of the case file");
      }
      record(e.option, e.value, "case file '" + path + "' line " + std::to_string(e.line));
    }
    PetscPopErrorHandler();
  }
  // The environment, then the command line, have the last word. Not PetscOptionsInsert again:
  // in PETSc 3.18 a second pass over arguments holding a "precedent" option (-skip_petscrc, -help)
  // marks an unrelated option as used (index argc), which hid a misspelt -eps_* from our check.
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  PetscErrorCode ierr = 0;
  if (const char* e = std::getenv("PETSC_OPTIONS"); e && *e) ierr = PetscOptionsInsertString(nullptr, e);
  if (!ierr) ierr = PetscOptionsInsertArgs(nullptr, static_cast<int>(user_args.size()), user_args.data());
  PetscPopErrorHandler();
  if (ierr)
    throw InputError("cannot insert the PETSC_OPTIONS and command-line options (PETSc's database holds at most 512 "
                     "options in all)");
  for (const auto& [name, value] : env) record(name, value, "environment PETSC_OPTIONS");
  for (const auto& [name, value] : cli) record(name, value, "command line");
}

std::string option_source(const std::string& name) {
  const std::string key = lower(name[0] == '-' ? name.substr(1) : name);
  for (const auto& e : sources())
    if (lower(e.name) == key) return e.source;
  return "";
}

std::string option_sources() {
  std::string out;
  for (const auto& e : option_settings()) out += "-" + e.name + (e.value.empty() ? "" : " " + e.value) + "  (" + e.source + ")\n";
  return out;
}

std::string resolved_options() {
  std::vector<std::array<std::string, 3>> rows;
  const auto& declared = declared_options();
  for (const auto& d : declared) rows.push_back({d.name, d.value, d.source});
  for (const auto& s : option_settings()) {
    const std::string name = "-" + s.name;
    if (std::none_of(declared.begin(), declared.end(), [&](const Declared& d) { return d.name == name; }))
      rows.push_back({name, s.value,
                      s.source + (is_solver_option(lower(s.name)) ? "; for PETSc's solvers" : "; not read by this command")});
  }
  std::size_t w0 = 0, w1 = 0;
  for (auto& r : rows) {
    if (r[1].empty()) r[1] = "\"\"";
    w0 = std::max(w0, r[0].size());
    w1 = std::max(w1, std::min<std::size_t>(r[1].size(), 40));
  }
  std::string out;
  for (const auto& r : rows)
    out += "  " + r[0] + std::string(w0 - r[0].size() + 2, ' ') + r[1] +
           std::string(r[1].size() < w1 ? w1 - r[1].size() + 2 : 2, ' ') + "(" + r[2] + ")\n";
  return out;
}

void check_unused_options(const std::vector<std::string>& owned, const std::vector<std::string>& known_prefixes,
                          bool solvers_pending) {
  PetscInt n = 0;
  char** names = nullptr;
  char** values = nullptr;
  if (PetscOptionsLeftGet(nullptr, &n, &names, &values)) throw InputError("cannot query the options database");
  std::string bad, bad_value;
  for (PetscInt i = 0; i < n && bad.empty(); ++i) {
    const std::string name = names[i];
    if (is_petsc_runtime_option(name)) continue;
    if (solvers_pending && is_solver_option(name)) continue;
    bool mine = false, known = false;
    for (const auto& p : owned) mine = mine || starts_with(name, p);
    for (const auto& p : known_prefixes) known = known || starts_with(name, p);
    // A case file (or $PETSC_OPTIONS) may hold the sections of several commands; a key typed on
    // the command line is meant for this one.
    if (mine || !known || option_source(name) == "command line") {
      bad = name;
      bad_value = values[i] ? values[i] : "";
    }
  }
  PetscOptionsLeftRestore(nullptr, &n, &names, &values);
  if (!bad.empty()) {
    const std::string from = option_source(bad);
    throw InputError("option -" + bad + " (value '" + bad_value + "'" + (from.empty() ? "" : ", " + from) +
                     ") is not read by this command: unknown key or misspelling; see `-help` for the keys allowed");
  }
}

}  // namespace stripes::io
