#pragma once
// A small HDF5 layer: files are written under a temporary name of their own (io::temporary_name) and
// made durable and renamed on commit(), so a failed or interrupted run never leaves a partial
// result under the final name. Every dataset carries "units" and "description" attributes
// (docs/output.md lists the schema per command) and a Fletcher32 checksum, verified on read.
// Reading a missing, foreign, damaged or corrupt file throws io::InputError naming it.
#include <hdf5.h>

#include <complex>
#include <string>
#include <vector>

namespace stripes::io {

class H5File {
 public:
  enum class Mode { create, read };
  H5File(const std::string& path, Mode mode);
  ~H5File();  // an uncommitted file in create mode is removed
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;

  void group(const std::string& path);  // creates intermediate groups
  // 1-D or row-major 2-D (rows x cols) datasets of doubles / integers.
  void write(const std::string& path, const std::vector<double>& data, const std::string& units,
             const std::string& description, std::size_t rows = 0, std::size_t cols = 0);
  void write(const std::string& path, const std::vector<long long>& data, const std::string& units,
             const std::string& description);
  void attr(const std::string& obj, const std::string& name, const std::string& value);
  void attr(const std::string& obj, const std::string& name, double value);
  void attr(const std::string& obj, const std::string& name, long long value);

  std::vector<double> read_doubles(const std::string& path) const;
  std::vector<long long> read_integers(const std::string& path) const;
  std::vector<std::size_t> shape(const std::string& path) const;
  std::string read_attr_string(const std::string& obj, const std::string& name) const;
  double read_attr_double(const std::string& obj, const std::string& name) const;
  long long read_attr_integer(const std::string& obj, const std::string& name) const;
  bool has_attr(const std::string& obj, const std::string& name) const;
  bool exists(const std::string& path) const;

  void commit();  // flush, close, rename tmp -> final (atomic on POSIX)
  const std::string& path() const { return path_; }

 private:
  hid_t open_obj(const std::string& obj) const;
  [[noreturn]] void throw_unreadable(const std::string& obj, const std::string& why) const;
  hid_t attr_owner(const std::string& obj, const std::string& name) const;
  void write_attr(const std::string& obj, const std::string& name, hid_t file_type, hid_t mem_type, const void* value);
  std::string path_, tmp_;
  hid_t file_ = -1;
  Mode mode_;
  bool committed_ = false;
  int cleanup_ = -1;  // io::remove_on_signal handle of the temporary file
};

// Provenance attributes on "/": stripes_version, git_revision, created_utc, command, case_file and
// the full options database used (as PETSc prints it).
struct Provenance {
  std::string command;
  std::string case_file;
};
void write_provenance(H5File& f, const Provenance& p);
// The number given to -key in a file's provenance `options` attribute ("-a 1 -b x ..."); NaN when
// the key is absent, has no value or its value is not a number (also when f has no such attribute).
double provenance_number(const H5File& f, const std::string& key);
std::string utc_now();

}  // namespace stripes::io
