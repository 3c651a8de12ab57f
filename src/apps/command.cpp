#include "command.hpp"

#include <algorithm>
#include <filesystem>

#include "stripes/io/case.hpp"
#include "stripes/io/error.hpp"

namespace stripes::apps {

static std::vector<const Command*>& mutable_registry() {
  static std::vector<const Command*> r;
  return r;
}

Command::Command(std::string n, std::string s, Run r, std::vector<std::string> p, Outputs o, bool reads_result_file)
    : name(std::move(n)), summary(std::move(s)), run(r), prefixes(std::move(p)), outputs(o), reads_result(reads_result_file) {
  auto& reg = mutable_registry();
  reg.push_back(this);
  std::sort(reg.begin(), reg.end(), [](const Command* a, const Command* b) { return a->name < b->name; });
}

const std::vector<const Command*>& registry() { return mutable_registry(); }

std::vector<std::string> Command::owned() const {
  std::vector<std::string> p = prefixes;
  if (outputs != Outputs::none) p.push_back("output");
  if (outputs == Outputs::h5_csv) p.push_back("csv");
  return p;
}

std::vector<std::string> known_prefixes() {
  std::vector<std::string> known;
  for (const Command* c : registry())
    for (const std::string& p : c->owned())
      if (std::find(known.begin(), known.end(), p) == known.end()) known.push_back(p);
  return known;
}

void Context::check_options(bool solvers_pending) const {
  if (!help || dry_run) io::check_unused_options(owned, known_prefixes(), solvers_pending);
}

void require_run_file(const std::string& path) {
  if (!path.ends_with(".h5")) throw io::InputError("'" + path + "' is not a run file: expected the .h5 output of `dem run`");
  if (!std::filesystem::exists(path)) throw io::InputError("run file '" + path + "' does not exist");
}

}  // namespace stripes::apps
