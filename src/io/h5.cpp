#include "stripes/io/h5.hpp"

#include <cmath>
#include <sstream>
#include <petscsys.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <stdexcept>

#include "stripes/io/case.hpp"
#include "stripes/io/error.hpp"
#include "stripes/io/files.hpp"
#include "stripes/io/signals.hpp"

namespace stripes {
const char* version();
const char* git_revision();
}  // namespace stripes

namespace stripes::io {
namespace {

// What HDF5 said, innermost first ("" when its error stack is empty).
std::string h5_reason() {
  std::string out;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned, const H5E_error2_t* e, void* p) -> herr_t {
        auto& o = *static_cast<std::string*>(p);
        if (e->desc && *e->desc && o.size() < 300) o += (o.empty() ? "" : "; ") + std::string(e->desc);
        return 0;
      },
      &out);
  return out;
}

void h5check(herr_t status, const std::string& what) {
  if (status < 0) throw InternalError("HDF5: " + what + " failed");
}
hid_t h5id(hid_t id, const std::string& what) {
  if (id < 0) throw InternalError("HDF5: " + what + " failed");
  return id;
}

// Datasets are chunked so that each chunk carries a Fletcher32 checksum, verified whenever it is
// read: a flipped bit in a result or a checkpoint is an error, not a number. Chunks of about 1 MiB
// (whole rows).
hid_t checksummed(int rank, const hsize_t* dims, std::size_t elem_size) {
  hid_t dcpl = h5id(H5Pcreate(H5P_DATASET_CREATE), "dataset properties");
  if (dims[0] == 0 || (rank == 2 && dims[1] == 0)) return dcpl;  // nothing to protect (and no chunk fits)
  hsize_t chunk[2] = {dims[0], rank == 2 ? dims[1] : 1};
  const hsize_t row = (rank == 2 ? dims[1] : 1) * elem_size;
  chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(dims[0], (1u << 20) / std::max<hsize_t>(row, 1)));
  h5check(H5Pset_chunk(dcpl, rank, chunk), "chunk");
  h5check(H5Pset_fletcher32(dcpl), "Fletcher32 checksum");
  return dcpl;
}

}  // namespace

H5File::H5File(const std::string& path, Mode mode) : path_(path), mode_(mode) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by the checks below
  if (mode == Mode::create) {
    tmp_ = temporary_name(path);
    // The 1.8 file format and later carry checksums of the file's metadata (superblock, object
    // headers) too; every HDF5 since 2008 and h5py read it.
    hid_t fapl = h5id(H5Pcreate(H5P_FILE_ACCESS), "file properties");
    H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST);
    file_ = H5Fcreate(tmp_.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, fapl);
    H5Pclose(fapl);
    if (file_ < 0) throw InternalError("cannot create output file '" + tmp_ + "'");
    cleanup_ = remove_on_signal(tmp_);
  } else {
    file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file_ < 0) {
      std::error_code ec;
      if (!std::filesystem::exists(path, ec)) throw InputError("file '" + path + "' does not exist");
      if (std::filesystem::is_directory(path, ec)) throw InputError("'" + path + "' is a directory, not an HDF5 file");
      if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError("'" + path + "' is not an HDF5 file (or is damaged at its start)");
      throw InputError("HDF5 file '" + path + "' is damaged and cannot be opened (" + h5_reason() + ")");
    }
  }
}

H5File::~H5File() {
  if (file_ >= 0) H5Fclose(file_);
  if (mode_ == Mode::create && !committed_) std::remove(tmp_.c_str());
  forget_on_signal(cleanup_);
}

void H5File::group(const std::string& path) {
  std::size_t pos = 0;
  while (pos != std::string::npos) {
    pos = path.find('/', pos + 1);
    const std::string sub = path.substr(0, pos);
    if (sub.empty() || sub == "/") continue;
    if (H5Lexists(file_, sub.c_str(), H5P_DEFAULT) > 0) continue;
    hid_t g = h5id(H5Gcreate2(file_, sub.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create group " + sub);
    H5Gclose(g);
  }
}

static void ensure_parent(H5File& f, const std::string& path) {
  const auto slash = path.rfind('/');
  if (slash != std::string::npos && slash > 0) f.group(path.substr(0, slash));
}

void H5File::write(const std::string& path, const std::vector<double>& data, const std::string& units,
                   const std::string& description, std::size_t rows, std::size_t cols) {
  ensure_parent(*this, path);
  hsize_t dims[2] = {rows ? rows : data.size(), cols};
  const int rank = rows ? 2 : 1;
  if (rows && rows * cols != data.size()) throw std::logic_error("H5File::write: shape mismatch for " + path);
  hid_t space = h5id(H5Screate_simple(rank, dims, nullptr), "dataspace");
  hid_t dcpl = checksummed(rank, dims, sizeof(double));
  hid_t ds = h5id(H5Dcreate2(file_, path.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
                  "create dataset " + path);
  H5Pclose(dcpl);
  if (!data.empty()) h5check(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "write " + path);
  H5Dclose(ds);
  H5Sclose(space);
  attr(path, "units", units);
  attr(path, "description", description);
}

void H5File::write(const std::string& path, const std::vector<long long>& data, const std::string& units,
                   const std::string& description) {
  ensure_parent(*this, path);
  hsize_t dims[1] = {data.size()};
  hid_t space = h5id(H5Screate_simple(1, dims, nullptr), "dataspace");
  hid_t dcpl = checksummed(1, dims, sizeof(long long));
  hid_t ds = h5id(H5Dcreate2(file_, path.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
                  "create dataset " + path);
  H5Pclose(dcpl);
  if (!data.empty())
    h5check(H5Dwrite(ds, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "write " + path);
  H5Dclose(ds);
  H5Sclose(space);
  attr(path, "units", units);
  attr(path, "description", description);
}

hid_t H5File::open_obj(const std::string& obj) const {
  const hid_t o = H5Oopen(file_, obj.c_str(), H5P_DEFAULT);
  if (o < 0 && mode_ == Mode::read) throw_unreadable(obj, h5_reason());
  return h5id(o, "open " + obj);
}

void H5File::throw_unreadable(const std::string& obj, const std::string& why) const {
  if (why.find("checksum") != std::string::npos)
    throw InputError("HDF5 file '" + path_ + "' is corrupt: " + obj + " does not match its checksum");
  if (!exists(obj)) throw InputError("HDF5 file '" + path_ + "' has no " + obj);
  throw InputError("HDF5 file '" + path_ + "': cannot read " + obj + " (" + (why.empty() ? "damaged" : why) + ")");
}

// Opens `obj` and removes an attribute `name` it already has, so that attributes can be rewritten.
hid_t H5File::attr_owner(const std::string& obj, const std::string& name) const {
  hid_t o = open_obj(obj);
  if (H5Aexists(o, name.c_str()) > 0) H5Adelete(o, name.c_str());
  return o;
}

void H5File::write_attr(const std::string& obj, const std::string& name, hid_t file_type, hid_t mem_type,
                        const void* value) {
  hid_t o = attr_owner(obj, name);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = h5id(H5Acreate2(o, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT), "attribute " + name);
  h5check(H5Awrite(a, mem_type, value), "write attribute " + name);
  H5Aclose(a);
  H5Sclose(space);
  H5Oclose(o);
}

void H5File::attr(const std::string& obj, const std::string& name, const std::string& value) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.empty() ? 1 : value.size());
  H5Tset_cset(type, H5T_CSET_UTF8);
  write_attr(obj, name, type, type, value.empty() ? "" : value.c_str());
  H5Tclose(type);
}

void H5File::attr(const std::string& obj, const std::string& name, double value) {
  write_attr(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}

void H5File::attr(const std::string& obj, const std::string& name, long long value) {
  write_attr(obj, name, H5T_STD_I64LE, H5T_NATIVE_LLONG, &value);
}

std::vector<std::size_t> H5File::shape(const std::string& path) const {
  const hid_t ds = H5Dopen2(file_, path.c_str(), H5P_DEFAULT);
  if (ds < 0) throw_unreadable(path, h5_reason());
  hid_t space = H5Dget_space(ds);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(rank > 0 ? rank : 0);
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  H5Sclose(space);
  H5Dclose(ds);
  return {dims.begin(), dims.end()};
}

std::vector<double> H5File::read_doubles(const std::string& path) const {
  std::size_t n = 1;
  for (auto d : shape(path)) n *= d;
  std::vector<double> out(n);
  const hid_t ds = H5Dopen2(file_, path.c_str(), H5P_DEFAULT);
  if (ds < 0) throw_unreadable(path, h5_reason());
  const herr_t rc = n ? H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) : 0;
  const std::string why = rc < 0 ? h5_reason() : "";
  H5Dclose(ds);
  if (rc < 0) throw_unreadable(path, why);
  return out;
}

std::vector<long long> H5File::read_integers(const std::string& path) const {
  std::size_t n = 1;
  for (auto d : shape(path)) n *= d;
  std::vector<long long> out(n);
  const hid_t ds = H5Dopen2(file_, path.c_str(), H5P_DEFAULT);
  if (ds < 0) throw_unreadable(path, h5_reason());
  const herr_t rc = n ? H5Dread(ds, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) : 0;
  const std::string why = rc < 0 ? h5_reason() : "";
  H5Dclose(ds);
  if (rc < 0) throw_unreadable(path, why);
  return out;
}

std::string H5File::read_attr_string(const std::string& obj, const std::string& name) const {
  hid_t o = open_obj(obj);
  const hid_t a = H5Aopen(o, name.c_str(), H5P_DEFAULT);
  if (a < 0) {
    const std::string why = h5_reason();
    H5Oclose(o);
    throw_unreadable(obj + " attribute " + name, why);
  }
  hid_t type = H5Aget_type(a);
  std::string s;
  herr_t rc;
  if (H5Tis_variable_str(type) > 0) {
    // Variable-length strings (h5py's default for str attributes).
    char* v = nullptr;
    hid_t mem = H5Tcopy(H5T_C_S1);
    H5Tset_size(mem, H5T_VARIABLE);
    H5Tset_cset(mem, H5Tget_cset(type));
    rc = H5Aread(a, mem, &v);
    if (rc >= 0 && v) s = v;
    if (rc >= 0 && v) H5free_memory(v);
    H5Tclose(mem);
  } else {
    // Fixed length: one byte more than stored, so that a string written without its terminating
    // nul (NULLPAD or SPACEPAD, e.g. by h5py from numpy bytes) keeps its last character.
    const std::size_t n = H5Tget_size(type);
    s.assign(n + 1, '\0');
    hid_t mem = H5Tcopy(H5T_C_S1);
    H5Tset_size(mem, n + 1);
    H5Tset_cset(mem, H5Tget_cset(type));
    rc = H5Aread(a, mem, s.data());
    H5Tclose(mem);
  }
  H5Tclose(type);
  H5Aclose(a);
  H5Oclose(o);
  if (rc < 0) throw_unreadable(obj + " attribute " + name, "");
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

namespace {
template <class T>
T read_scalar_attr(hid_t o, const std::string& name, hid_t mem, std::string* why) {
  T v{};
  const hid_t a = H5Aopen(o, name.c_str(), H5P_DEFAULT);
  if (a < 0 || H5Aread(a, mem, &v) < 0) {
    *why = h5_reason();
    if (why->empty()) *why = "unreadable";
  }
  if (a >= 0) H5Aclose(a);
  return v;
}
}  // namespace

double H5File::read_attr_double(const std::string& obj, const std::string& name) const {
  hid_t o = open_obj(obj);
  std::string why;
  const double v = read_scalar_attr<double>(o, name, H5T_NATIVE_DOUBLE, &why);
  H5Oclose(o);
  if (!why.empty()) throw_unreadable(obj + " attribute " + name, why);
  return v;
}

long long H5File::read_attr_integer(const std::string& obj, const std::string& name) const {
  hid_t o = open_obj(obj);
  std::string why;
  const long long v = read_scalar_attr<long long>(o, name, H5T_NATIVE_LLONG, &why);
  H5Oclose(o);
  if (!why.empty()) throw_unreadable(obj + " attribute " + name, why);
  return v;
}

bool H5File::has_attr(const std::string& obj, const std::string& name) const {
  if (obj != "/" && !exists(obj)) return false;
  hid_t o = open_obj(obj);
  const bool yes = H5Aexists(o, name.c_str()) > 0;
  H5Oclose(o);
  return yes;
}

bool H5File::exists(const std::string& path) const {
  return H5Lexists(file_, path.c_str(), H5P_DEFAULT) > 0;
}

void H5File::commit() {
  if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0 || H5Fclose(file_) < 0) {
    file_ = -1;
    throw InternalError("cannot write '" + path_ + "' (" + h5_reason() + ")");
  }
  file_ = -1;
  if (mode_ == Mode::create) commit_file(tmp_, path_);
  committed_ = true;
}

std::string utc_now() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

double provenance_number(const H5File& f, const std::string& key) {
  if (!f.has_attr("/", "options")) return NAN;
  std::istringstream in(f.read_attr_string("/", "options"));
  std::string w;
  while (in >> w)
    if (w == key && in >> w) {
      try {
        return std::stod(w);
      } catch (...) {
        return NAN;
      }
    }
  return NAN;
}

void write_provenance(H5File& f, const Provenance& p) {
  f.attr("/", "stripes_version", std::string(stripes::version()));
  f.attr("/", "git_revision", std::string(stripes::git_revision()));
  f.attr("/", "created_utc", utc_now());
  f.attr("/", "command", p.command);
  f.attr("/", "case_file", p.case_file);
  char* all = nullptr;
  if (PetscOptionsGetAll(nullptr, &all) == 0 && all) {
    f.attr("/", "options", std::string(all));
    PetscFree(all);
  }
  f.attr("/", "option_sources", option_sources());  // which layer set each value (docs/cli.md)
  f.attr("/", "units", std::string("nondimensional: lengths in d, times in sqrt(d/g), stresses in rho_s g d"));
}

}  // namespace stripes::io
