#include "stripes/io/options.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "stripes/io/case.hpp"

namespace stripes::io {
namespace {

std::string fmt(double x) { return io::format_number(x, 10); }

bool& help_flag() {
  static bool on = false;
  return on;
}

std::vector<Declared>& registry() {
  static std::vector<Declared> r;
  return r;
}

// The shortest text that reads back as the same double.
std::string shortest(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), x);
  return std::string(buf, r.ptr);
}

std::string abbreviate(const std::string& s) { return s.size() <= 80 ? s : s.substr(0, 77) + "..."; }

bool is_hex(const std::string& s) {
  const std::size_t i = (!s.empty() && (s[0] == '+' || s[0] == '-')) ? 1 : 0;
  return s.size() > i + 1 && s[i] == '0' && (s[i + 1] == 'x' || s[i + 1] == 'X');
}

// Decimal notation only: [sign] digits [. digits] [e [sign] digits], with a digit before or after
// the point. strtod alone also takes hexadecimal, "inf", "nan" and leading blanks.
bool is_decimal(const std::string& s) {
  std::size_t i = 0, n = s.size();
  auto digits = [&] {
    const std::size_t from = i;
    while (i < n && s[i] >= '0' && s[i] <= '9') ++i;
    return i - from;
  };
  if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t mant = digits();
  if (i < n && s[i] == '.') {
    ++i;
    mant += digits();
  }
  if (mant == 0) return false;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == n;
}

double to_real(const std::string& key, const std::string& text, const std::string& allowed) {
  if (is_hex(text))
    throw InputError("option " + key + ": value '" + text + "' is hexadecimal; expected a decimal number, " + allowed);
  if (!is_decimal(text))
    throw InputError("option " + key + ": value '" + abbreviate(text) + "' is not a number; expected " + allowed);
  errno = 0;
  const double v = std::strtod(text.c_str(), nullptr);
  // glibc sets ERANGE for results below the normal range too: a subnormal (1e-310) is a number,
  // only an overflow or an underflow to zero from non-zero digits loses the value.
  if (!std::isfinite(v))
    throw InputError("option " + key + ": value '" + text + "' is beyond the range of a double (|x| < 1.8e308); expected " +
                     allowed);
  const bool nonzero_digits = text.find_first_of("123456789") < text.find_first_of("eE");
  if (v == 0.0 && nonzero_digits)
    throw InputError("option " + key + ": value '" + text +
                     "' is below the smallest double (4.9e-324) and would read as 0; expected " + allowed);
  return v;
}

void check_petsc(PetscErrorCode ierr, const std::string& what) {
  if (ierr) throw InputError("reading " + what + " failed (PETSc error " + std::to_string(ierr) + ")");
}

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != ' ') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

}  // namespace

RealCheck in_open(double lo, double hi) {
  return {[=](double x) { return x > lo && x < hi; }, "a value in (" + fmt(lo) + ", " + fmt(hi) + ")"};
}
RealCheck in_closed(double lo, double hi) {
  return {[=](double x) { return x >= lo && x <= hi; }, "a value in [" + fmt(lo) + ", " + fmt(hi) + "]"};
}
RealCheck positive() { return {[](double x) { return x > 0; }, "a positive number"}; }
RealCheck non_negative() { return {[](double x) { return x >= 0; }, "a non-negative number"}; }
RealCheck any_real() { return {[](double) { return true; }, "a real number"}; }
IntCheck int_at_least(PetscInt lo) {
  return {[=](PetscInt x) { return x >= lo; }, "an integer >= " + std::to_string(lo)};
}
IntCheck int_in(PetscInt lo, PetscInt hi) {
  return {[=](PetscInt x) { return x >= lo && x <= hi; },
          "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"};
}

Options::Options(MPI_Comm comm, const std::string& prefix, const std::string& title)
    : comm_(comm), prefix_(prefix), title_(title) {}

std::string Options::key(const std::string& name) const {
  // Accept both "-theta" and "-flow_theta" for a block with prefix "flow_".
  std::string bare = name[0] == '-' ? name.substr(1) : name;
  if (!prefix_.empty() && bare.rfind(prefix_, 0) == 0) bare = bare.substr(prefix_.size());
  return "-" + bare;
}

std::string Options::full(const std::string& name) const { return "-" + prefix_ + key(name).substr(1); }

std::optional<std::string> Options::raw(const std::string& name) const {
  // PETSc copies into a buffer of our size and cuts what does not fit without a word: grow it
  // until the value fits (a 300-point table is more than 4 KB).
  for (std::size_t size = 4096;; size *= 4) {
    std::vector<char> buf(size, '\0');
    PetscBool set = PETSC_FALSE;
    check_petsc(PetscOptionsGetString(nullptr, prefix_.empty() ? nullptr : prefix_.c_str(), key(name).c_str(),
                                      buf.data(), buf.size(), &set),
                full(name));
    if (!set) return std::nullopt;
    const std::size_t len = std::strlen(buf.data());
    if (len + 1 < size) return std::string(buf.data(), len);
  }
}

void Options::declare(Declared d) {
  const std::string from = option_source(d.name);
  d.source = from.empty() ? "default" : from;
  auto& reg = registry();
  for (auto& e : reg)
    if (e.name == d.name) {
      e = d;  // read again (by another block): the last reading is what the command uses
      return;
    }
  reg.push_back(d);
  if (!help_requested()) return;
  if (!titled_) {
    PetscPrintf(comm_, "\n%s:\n", title_.c_str());
    titled_ = true;
  }
  PetscPrintf(comm_, "  %s <%s>  %s\n      default %s%s; allowed: %s\n", d.name.c_str(), d.type.c_str(), d.help.c_str(),
              d.def.empty() ? "(none)" : d.def.c_str(),
              d.source == "default" ? "" : ("; now " + d.value + " (" + d.source + ")").c_str(), d.allowed.c_str());
}

double Options::real(const std::string& name, const std::string& help, double def, const RealCheck& check) {
  double value = def;
  if (auto r = raw(name)) value = to_real(full(name), *r, check.allowed);
  declare({full(name), "real", help, shortest(def), shortest(value), check.allowed, ""});
  if (!check.ok(value))
    throw InputError("option " + full(name) + ": value '" + fmt(value) + "' is out of range; expected " + check.allowed);
  return value;
}

PetscInt Options::integer(const std::string& name, const std::string& help, PetscInt def, const IntCheck& check) {
  const std::string f = full(name);
  PetscInt value = def;
  if (auto r = raw(name)) {
    const std::string& s = *r;
    if (is_hex(s))
      throw InputError("option " + f + ": value '" + s + "' is hexadecimal; expected a decimal integer, " + check.allowed);
    const bool digits = !s.empty() && std::all_of(s.begin() + (s[0] == '+' || s[0] == '-'), s.end(), [](char c) {
      return c >= '0' && c <= '9';
    }) && s.size() > static_cast<std::size_t>(s[0] == '+' || s[0] == '-');
    if (!digits) throw InputError("option " + f + ": value '" + s + "' is not an integer; expected " + check.allowed);
    errno = 0;
    const long long v = std::strtoll(s.c_str(), nullptr, 10);
    // PetscInt is 32-bit here: a value that does not fit would wrap silently (4294967320 -> 24).
    if (errno != 0 || v < static_cast<long long>(PETSC_MIN_INT) || v > static_cast<long long>(PETSC_MAX_INT))
      throw InputError("option " + f + ": value '" + s + "' does not fit a " + std::to_string(8 * sizeof(PetscInt)) +
                       "-bit integer; expected " + check.allowed);
    value = static_cast<PetscInt>(v);
  }
  declare({f, "int", help, std::to_string(def), std::to_string(value), check.allowed, ""});
  if (!check.ok(value))
    throw InputError("option " + f + ": value '" + std::to_string(value) + "' is out of range; expected " +
                     check.allowed);
  return value;
}

bool Options::flag(const std::string& name, const std::string& help, bool def) {
  const std::string f = full(name);
  bool value = def;
  if (auto r = raw(name)) {
    // YAML 1.2 core schema booleans, PETSc's 1/0, and a bare flag (`-dispersion_auto`). YAML 1.1's
    // yes/no/on/off are not booleans in YAML 1.2 (`no` is a string there): refused, not guessed.
    static const std::vector<std::string> yes = {"", "true", "True", "TRUE", "1"}, no = {"false", "False", "FALSE", "0"};
    if (std::find(yes.begin(), yes.end(), *r) != yes.end())
      value = true;
    else if (std::find(no.begin(), no.end(), *r) != no.end())
      value = false;
    else
      throw InputError("option " + f + ": value '" + *r +
                       "' is not a boolean; expected true or false (also True, TRUE, False, FALSE, 1, 0)");
  }
  declare({f, "bool", help, def ? "true" : "false", value ? "true" : "false", "true, false", ""});
  return value;
}

std::string Options::string(const std::string& name, const std::string& help, const std::string& def) {
  std::string value = def;
  if (auto r = raw(name)) value = *r;
  declare({full(name), "string", help, def, value, "any text", ""});
  return value;
}

std::string Options::choice(const std::string& name, const std::string& help, const std::vector<std::string>& allowed,
                            const std::string& def) {
  std::string value = def;
  if (auto r = raw(name)) value = *r;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  declare({full(name), "choice", help, def, value, list, ""});
  if (std::find(allowed.begin(), allowed.end(), value) == allowed.end())
    throw InputError("option " + full(name) + ": value '" + value + "' is not allowed; expected one of " + list);
  return value;
}

std::vector<double> Options::reals(const std::string& name, const std::string& help, const std::vector<double>& def,
                                   const RealCheck& check, std::size_t max_len) {
  const std::string f = full(name);
  std::vector<double> value = def;
  if (auto r = raw(name)) {
    value.clear();
    for (const auto& item : split_commas(*r)) {
      if (!is_decimal(item))
        throw InputError("option " + f + ": value '" + abbreviate(*r) + "' is not a comma-separated list of numbers ('" +
                         item + "')");
      value.push_back(to_real(f, item, check.allowed));
    }
    if (value.size() > max_len)
      throw InputError("option " + f + ": " + std::to_string(value.size()) + " entries; at most " +
                       std::to_string(max_len) + " allowed");
  }
  auto join = [](const std::vector<double>& v) {
    std::string s;
    for (double x : v) s += (s.empty() ? "" : ",") + shortest(x);
    return s;
  };
  declare({f, "reals", help, join(def), join(value),
           "at most " + std::to_string(max_len) + " comma-separated entries, each " + check.allowed, ""});
  for (double x : value)
    if (!check.ok(x))
      throw InputError("option " + f + ": entry '" + fmt(x) + "' is out of range; expected " + check.allowed);
  return value;
}

const std::vector<Declared>& declared_options() { return registry(); }

void set_help_requested(bool on) { help_flag() = on; }
bool help_requested() { return help_flag(); }

}  // namespace stripes::io
