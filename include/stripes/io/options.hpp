#pragma once
// Reading the PETSc options database (public API only) with validation at the point of reading.
//
// Every value a command uses is read through an Options block, and each read declares the option
// (name, type, default, help with units, what is allowed) in one registry: `-help` prints it, ours
// before anything of PETSc's, and `-dry_run` lists it with the value and where the value came from.
// A value that fails its check throws InputError naming the key, the value and what is allowed.
//
// Values (docs/cli.md): reals in decimal notation (hexadecimal, inf and nan refused; subnormals
// accepted; beyond the range of a double refused); integers in decimal and within PetscInt;
// booleans as the YAML 1.2 core schema has them (true, True, TRUE, false, False, FALSE), 1 and 0,
// and a bare flag on the command line.
#include <petscsys.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "stripes/io/error.hpp"

namespace stripes::io {

// What values a key allows: the predicate, and the words the error message uses for it.
struct RealCheck {
  std::function<bool(double)> ok;
  std::string allowed;
};
struct IntCheck {
  std::function<bool(PetscInt)> ok;
  std::string allowed;
};

RealCheck in_open(double lo, double hi);    // lo < x < hi
RealCheck in_closed(double lo, double hi);  // lo <= x <= hi
RealCheck positive();                       // x > 0
RealCheck non_negative();                   // x >= 0
RealCheck any_real();
IntCheck int_at_least(PetscInt lo);
IntCheck int_in(PetscInt lo, PetscInt hi);

// One declared option: what `-help` prints and `-dry_run` lists.
struct Declared {
  std::string name;     // "-flow_theta"
  std::string type;     // real, int, bool, string, choice, reals
  std::string help;     // with units
  std::string def;      // default as text
  std::string value;    // the value read, as text
  std::string allowed;  // words for what is allowed
  std::string source;   // "default" or the layer that set it (case file line, environment, command line)
};

class Options {
 public:
  // prefix without the leading dash, e.g. "flow_"; keys are then given in full ("-flow_theta").
  Options(MPI_Comm comm, const std::string& prefix, const std::string& title);
  Options(const Options&) = delete;
  Options& operator=(const Options&) = delete;

  double real(const std::string& name, const std::string& help, double def, const RealCheck& check);
  PetscInt integer(const std::string& name, const std::string& help, PetscInt def, const IntCheck& check);
  bool flag(const std::string& name, const std::string& help, bool def);
  std::string string(const std::string& name, const std::string& help, const std::string& def);
  // One of `allowed`; anything else is an InputError listing them.
  std::string choice(const std::string& name, const std::string& help, const std::vector<std::string>& allowed,
                     const std::string& def);
  // A comma-separated list of reals; `def` is used when the key is absent. Each entry is checked.
  std::vector<double> reals(const std::string& name, const std::string& help, const std::vector<double>& def,
                            const RealCheck& check, std::size_t max_len = 64);
  // Nothing to close (kept so that a block reads as one unit at its call site).
  void end() {}

 private:
  std::string key(const std::string& name) const;   // "-theta"
  std::string full(const std::string& name) const;  // "-flow_theta"
  std::optional<std::string> raw(const std::string& name) const;
  void declare(Declared d);
  MPI_Comm comm_;
  std::string prefix_, title_;
  bool titled_ = false;
};

// Every option read so far, in the order first read.
const std::vector<Declared>& declared_options();

// -help: commands read (and so print) their options, then stop. Set by the front end, which keeps
// -help away from PETSc unless `-help petsc` asks for PETSc's own text too.
void set_help_requested(bool on);
bool help_requested();

}  // namespace stripes::io
