// RAII layer over the HDF5 C API: handles, the atomic writer and the validating reader.
#include "io/h5file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <type_traits>
#include <unistd.h>

namespace vs {

static_assert(std::is_same_v<hid_t, std::int64_t>, "h5file.hpp stores HDF5 handles as int64");

namespace {

// Turns off HDF5's printing of its error stack; failures are reported as IoError instead.
void silence_hdf5() {
  static const bool silenced = H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) >= 0;
  (void)silenced;
}

// The innermost description on HDF5's error stack (the most specific reason), clearing the stack.
std::string hdf5_reason() {
  std::string reason;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
        if (e->desc != nullptr && *e->desc != '\0') *static_cast<std::string*>(out) = e->desc;
        return 0;
      },
      &reason);
  H5Eclear2(H5E_DEFAULT);
  return reason.empty() ? "unknown HDF5 error" : reason;
}

// "<file>: <object>: <what>".
IoError fail(const std::string& file, const std::string& object, const std::string& what) {
  return IoError(file + ": " + object + ": " + what);
}

// As fail(), with HDF5's reason appended.
IoError fail_hdf5(const std::string& file, const std::string& object, const std::string& what) {
  return fail(file, object, what + " (" + hdf5_reason() + ")");
}

// An owned HDF5 identifier, closed by its close function.
class Hid {
public:
  Hid(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Hid() {
    if (id_ >= 0) close_(id_);
  }
  Hid(Hid&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  operator hid_t() const { return id_; }
  bool ok() const { return id_ >= 0; }

private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// The in-memory and in-file HDF5 types of each H5Scalar.
template <class T> struct H5Type;
template <> struct H5Type<double> {
  static hid_t memory() { return H5T_NATIVE_DOUBLE; }
  static hid_t stored() { return H5T_IEEE_F64LE; }
  static constexpr const char* name = "float64";
};
template <> struct H5Type<float> {
  static hid_t memory() { return H5T_NATIVE_FLOAT; }
  static hid_t stored() { return H5T_IEEE_F32LE; }
  static constexpr const char* name = "float32";
};
template <> struct H5Type<std::int32_t> {
  static hid_t memory() { return H5T_NATIVE_INT32; }
  static hid_t stored() { return H5T_STD_I32LE; }
  static constexpr const char* name = "int32";
};
template <> struct H5Type<std::int64_t> {
  static hid_t memory() { return H5T_NATIVE_INT64; }
  static hid_t stored() { return H5T_STD_I64LE; }
  static constexpr const char* name = "int64";
};

// Whether values stored as type t convert to T without loss: same class, no narrowing.
template <H5Scalar T> bool converts_exactly(hid_t t) {
  const H5T_class_t cls = H5Tget_class(t);
  const std::size_t size = H5Tget_size(t);
  if constexpr (std::is_floating_point_v<T>)
    return cls == H5T_FLOAT && size <= sizeof(T);
  else if (cls != H5T_INTEGER)
    return false;
  else
    return H5Tget_sign(t) == H5T_SGN_2 ? size <= sizeof(T) : size < sizeof(T);
}

// A short name of a stored type, e.g. "float32", "uint16", "string".
std::string describe(hid_t t) {
  const std::string bits = std::to_string(8 * H5Tget_size(t));
  switch (H5Tget_class(t)) {
  case H5T_FLOAT: return "float" + bits;
  case H5T_INTEGER: return (H5Tget_sign(t) == H5T_SGN_2 ? "int" : "uint") + bits;
  case H5T_STRING: return "string";
  default: return "a non-numeric type";
  }
}

// "[a, b]" of a shape.
template <class Int> std::string shape_text(std::span<const Int> dims) {
  std::string s = "[";
  for (std::size_t i = 0; i < dims.size(); ++i) s += (i ? ", " : "") + std::to_string(dims[i]);
  return s + "]";
}

// An object path with a leading '/', e.g. "a/b" -> "/a/b"; "" -> "/".
std::string absolute(const std::string& name) {
  return name.starts_with('/') ? name : "/" + name;
}

// Whether an object exists at path, checking each link of the path so that a missing group is no error.
bool exists(hid_t file, const std::string& path) {
  const std::string p = absolute(path);
  std::size_t pos = 1;
  while (pos < p.size()) {
    const std::size_t next = p.find('/', pos);
    const std::string prefix = p.substr(0, next);
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0 ||
        H5Oexists_by_name(file, prefix.c_str(), H5P_DEFAULT) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
    if (next == std::string::npos) break;
    pos = next + 1;
  }
  return true;
}

// A link-creation property list that creates missing intermediate groups.
Hid intermediate_groups() {
  Hid lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  if (lcpl.ok()) H5Pset_create_intermediate_group(lcpl, 1);
  return lcpl;
}

// Replaces attribute name on obj by one of the given type and space holding buf (unread if space is empty).
void write_attr(const std::string& file, const std::string& object, hid_t obj, const std::string& name, hid_t stored,
                hid_t memory, hid_t space, const void* buf) {
  const std::string what = "attribute '" + name + "'";
  if (H5Aexists(obj, name.c_str()) > 0 && H5Adelete(obj, name.c_str()) < 0)
    throw fail_hdf5(file, object, "cannot replace " + what);
  Hid attr(H5Acreate2(obj, name.c_str(), stored, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.ok() || (H5Sget_simple_extent_npoints(space) > 0 && H5Awrite(attr, memory, buf) < 0))
    throw fail_hdf5(file, object, "cannot write " + what);
}

} // namespace

void check_writable(const std::string& path) {
  namespace fs = std::filesystem;
  const auto refuse = [&](const std::string& why) { return IoError("cannot write '" + path + "': " + why); };
  if (path.empty()) throw refuse("empty path");
  std::error_code ec;
  const fs::path p(path);
  const fs::file_status st = fs::status(p, ec);
  if (fs::is_directory(st)) throw refuse("it is a directory");
  if (fs::exists(st) && !fs::is_regular_file(st)) throw refuse("it exists and is not a regular file");
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  const fs::file_status dst = fs::status(dir, ec);
  if (!fs::exists(dst)) throw refuse("directory '" + dir.string() + "' does not exist");
  if (!fs::is_directory(dst)) throw refuse("'" + dir.string() + "' is not a directory");
  if (access(dir.c_str(), W_OK | X_OK) != 0)
    throw refuse("directory '" + dir.string() + "' is not writable (" + std::strerror(errno) + ")");
}

// ---------------------------------------------------------------------------------------------- H5Writer

H5Writer::H5Writer(std::string path) : path_(std::move(path)) {
  silence_hdf5();
  check_writable(path_);
  partial_ = path_ + ".partial-" + std::to_string(getpid());
  file_ = H5Fcreate(partial_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) throw fail_hdf5(path_, partial_, "cannot create the partial file");
}

H5Writer::~H5Writer() {
  if (file_ >= 0) {
    H5Fclose(file_);
    std::remove(partial_.c_str());
  }
}

std::int64_t H5Writer::file() const {
  if (file_ < 0) throw IoError(path_ + ": written to after commit");
  return file_;
}

template <H5Scalar T>
void H5Writer::write_array(const std::string& name, std::span<const T> v, std::span<const std::size_t> dims,
                           const Chunking& layout) {
  const std::string obj = absolute(name);
  std::size_t count = 1;
  for (const std::size_t d : dims) count *= d;
  if (obj == "/") throw fail(path_, obj, "a dataset needs a name");
  if (v.size() != count) throw fail(path_, obj, std::to_string(v.size()) + " values for shape " + shape_text(dims));
  if (layout.deflate < 0 || layout.deflate > 9)
    throw fail(path_, obj, "deflate level " + std::to_string(layout.deflate) + " is not in 0..9");
  const std::vector<hsize_t> hdims(dims.begin(), dims.end());
  Hid space(H5Screate_simple(static_cast<int>(hdims.size()), hdims.data(), nullptr), H5Sclose);
  Hid dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!space.ok() || !dcpl.ok()) throw fail_hdf5(path_, obj, "cannot describe the dataset");
  if (layout.chunk > 0 && count > 0) {
    const hsize_t chunk = std::min<hsize_t>(layout.chunk, count);
    if (H5Pset_chunk(dcpl, 1, &chunk) < 0 || (layout.deflate > 0 && layout.shuffle && H5Pset_shuffle(dcpl) < 0) ||
        (layout.deflate > 0 && H5Pset_deflate(dcpl, layout.deflate) < 0))
      throw fail_hdf5(path_, obj, "cannot set chunking");
  }
  const Hid lcpl = intermediate_groups();
  Hid dset(H5Dcreate2(file(), obj.c_str(), H5Type<T>::stored(), space, lcpl, dcpl, H5P_DEFAULT), H5Dclose);
  if (!dset.ok()) throw fail_hdf5(path_, obj, "cannot create the dataset");
  if (count > 0 && H5Dwrite(dset, H5Type<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw fail_hdf5(path_, obj, "cannot write the dataset");
}

void H5Writer::write_strings(const std::string& name, const std::vector<std::string>& v) {
  const std::string obj = absolute(name);
  if (obj == "/") throw fail(path_, obj, "a dataset needs a name");
  std::vector<const char*> ptrs;
  for (const std::string& s : v) {
    if (s.find('\0') != std::string::npos) throw fail(path_, obj, "a string contains a NUL character");
    ptrs.push_back(s.c_str());
  }
  const hsize_t n = v.size();
  Hid space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  Hid type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  const Hid lcpl = intermediate_groups();
  Hid dset(H5Dcreate2(file(), obj.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!dset.ok()) throw fail_hdf5(path_, obj, "cannot create the dataset");
  if (n > 0 && H5Dwrite(dset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()) < 0)
    throw fail_hdf5(path_, obj, "cannot write the dataset");
}

void H5Writer::write_vector(const std::string& name, std::span<const double> v, const Chunking& layout) {
  const std::size_t dims[] = {v.size()};
  write_array(name, v, dims, layout);
}
void H5Writer::write_vector(const std::string& name, std::span<const float> v, const Chunking& layout) {
  const std::size_t dims[] = {v.size()};
  write_array(name, v, dims, layout);
}
void H5Writer::write_vector(const std::string& name, std::span<const std::int32_t> v, const Chunking& layout) {
  const std::size_t dims[] = {v.size()};
  write_array(name, v, dims, layout);
}
void H5Writer::write_vector(const std::string& name, std::span<const std::int64_t> v, const Chunking& layout) {
  const std::size_t dims[] = {v.size()};
  write_array(name, v, dims, layout);
}

void H5Writer::write_matrix(const std::string& name, std::span<const double> v, std::size_t rows, std::size_t cols) {
  const std::size_t dims[] = {rows, cols};
  write_array(name, v, dims, {});
}
void H5Writer::write_matrix(const std::string& name, std::span<const float> v, std::size_t rows, std::size_t cols) {
  const std::size_t dims[] = {rows, cols};
  write_array(name, v, dims, {});
}
void H5Writer::write_matrix(const std::string& name, std::span<const std::int32_t> v, std::size_t rows,
                            std::size_t cols) {
  const std::size_t dims[] = {rows, cols};
  write_array(name, v, dims, {});
}
void H5Writer::write_matrix(const std::string& name, std::span<const std::int64_t> v, std::size_t rows,
                            std::size_t cols) {
  const std::size_t dims[] = {rows, cols};
  write_array(name, v, dims, {});
}

std::int64_t H5Writer::open_object(const std::string& object) {
  const std::string obj = absolute(object);
  if (exists(file(), obj)) {
    const hid_t id = H5Oopen(file(), obj.c_str(), H5P_DEFAULT);
    if (id < 0) throw fail_hdf5(path_, obj, "cannot open");
    return id;
  }
  const Hid lcpl = intermediate_groups();
  const hid_t id = H5Gcreate2(file(), obj.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) throw fail_hdf5(path_, obj, "cannot create the group");
  return id;
}

void H5Writer::set_double_attr(const std::string& object, const std::string& name, double value) {
  Hid obj(open_object(object), H5Oclose);
  Hid space(H5Screate(H5S_SCALAR), H5Sclose);
  write_attr(path_, absolute(object), obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, space, &value);
}

void H5Writer::set_int_attr(const std::string& object, const std::string& name, std::int64_t value) {
  Hid obj(open_object(object), H5Oclose);
  Hid space(H5Screate(H5S_SCALAR), H5Sclose);
  write_attr(path_, absolute(object), obj, name, H5T_STD_I64LE, H5T_NATIVE_INT64, space, &value);
}

void H5Writer::set_string_attr(const std::string& object, const std::string& name, const std::string& value) {
  if (value.find('\0') != std::string::npos)
    throw fail(path_, absolute(object), "attribute '" + name + "' contains a NUL character");
  Hid obj(open_object(object), H5Oclose);
  Hid space(H5Screate(H5S_SCALAR), H5Sclose);
  Hid type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  const char* text = value.c_str();
  write_attr(path_, absolute(object), obj, name, type, type, space, &text);
}

void H5Writer::set_doubles_attr(const std::string& object, const std::string& name, std::span<const double> values) {
  Hid obj(open_object(object), H5Oclose);
  const hsize_t n = values.size();
  Hid space(n > 0 ? H5Screate_simple(1, &n, nullptr) : H5Screate(H5S_NULL), H5Sclose);
  write_attr(path_, absolute(object), obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, space, values.data());
}

void H5Writer::set_provenance(const std::string& schema) {
  set_string_attr("/", "schema", schema);
  set_string_attr("/", "program", "vibrosweep");
  set_string_attr("/", "program_version", VIBROSWEEP_VERSION);
}

void H5Writer::finish(std::int64_t complete) {
  set_int_attr("/", "complete", complete);
  const hid_t f = file_;
  file_ = -1;
  if (H5Fclose(f) < 0) {
    const IoError e = fail_hdf5(path_, partial_, "cannot close the partial file");
    std::remove(partial_.c_str());
    throw e;
  }
  if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
    const IoError e =
        fail(path_, partial_, std::string("cannot rename to the final path (") + std::strerror(errno) + ")");
    std::remove(partial_.c_str());
    throw e;
  }
}

void H5Writer::commit() {
  finish(1);
}

void H5Writer::commit_incomplete() {
  finish(0);
}

// ---------------------------------------------------------------------------------------------- H5Reader

H5Reader::H5Reader(std::string path) : path_(std::move(path)) {
  silence_hdf5();
  std::error_code ec;
  const auto st = std::filesystem::status(path_, ec);
  if (!std::filesystem::exists(st)) throw IoError(path_ + ": no such file");
  if (std::filesystem::is_directory(st)) throw IoError(path_ + ": is a directory, not an HDF5 file");
  file_ = H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) throw IoError(path_ + ": cannot open as an HDF5 file (" + hdf5_reason() + ")");
}

H5Reader::~H5Reader() {
  if (file_ >= 0) H5Fclose(file_);
}

bool H5Reader::has(const std::string& object) const {
  return exists(file_, object);
}

bool H5Reader::has_attr(const std::string& object, const std::string& name) const {
  if (!has(object)) return false;
  Hid obj(H5Oopen(file_, absolute(object).c_str(), H5P_DEFAULT), H5Oclose);
  const bool found = obj.ok() && H5Aexists(obj, name.c_str()) > 0;
  H5Eclear2(H5E_DEFAULT);
  return found;
}

template <H5Scalar T>
Array2<T> H5Reader::read_array(const std::string& name, int rank, const std::size_t* expected) const {
  const std::string obj = absolute(name);
  if (!has(obj)) throw fail(path_, obj, "missing dataset");
  Hid dset(H5Oopen(file_, obj.c_str(), H5P_DEFAULT), H5Oclose);
  if (!dset.ok()) throw fail_hdf5(path_, obj, "cannot open");
  if (H5Iget_type(dset) != H5I_DATASET) throw fail(path_, obj, "is not a dataset");
  Hid space(H5Dget_space(dset), H5Sclose);
  Hid type(H5Dget_type(dset), H5Tclose);
  const int stored_rank = space.ok() ? H5Sget_simple_extent_ndims(space) : -1;
  if (stored_rank < 0 || !type.ok()) throw fail_hdf5(path_, obj, "cannot query the dataset");
  if (stored_rank != rank)
    throw fail(path_, obj, "has rank " + std::to_string(stored_rank) + ", expected " + std::to_string(rank));
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  const std::span<const hsize_t> shape(dims, rank);
  if (expected != nullptr && !std::equal(shape.begin(), shape.end(), expected))
    throw fail(path_, obj,
               "has shape " + shape_text(shape) + ", expected " +
                   shape_text(std::span<const std::size_t>(expected, rank)));
  if (!converts_exactly<T>(type))
    throw fail(path_, obj, "is stored as " + describe(type) + ", which does not convert exactly to " + H5Type<T>::name);
  Array2<T> a;
  a.rows = dims[0];
  a.cols = rank == 2 ? dims[1] : 1;
  a.data.resize(a.rows * a.cols);
  if (!a.data.empty() && H5Dread(dset, H5Type<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, a.data.data()) < 0)
    throw fail_hdf5(path_, obj, "cannot read the dataset");
  return a;
}

template <H5Scalar T> std::vector<T> H5Reader::read_vector(const std::string& name) const {
  return read_array<T>(name, 1, nullptr).data;
}

template <H5Scalar T> std::vector<T> H5Reader::read_vector(const std::string& name, std::size_t expected) const {
  return read_array<T>(name, 1, &expected).data;
}

template <H5Scalar T> Array2<T> H5Reader::read_matrix(const std::string& name) const {
  return read_array<T>(name, 2, nullptr);
}

template <H5Scalar T>
Array2<T> H5Reader::read_matrix(const std::string& name, std::size_t rows, std::size_t cols) const {
  const std::size_t expected[] = {rows, cols};
  return read_array<T>(name, 2, expected);
}

#define VS_H5_READERS(T)                                                                                               \
  template std::vector<T> H5Reader::read_vector<T>(const std::string&) const;                                          \
  template std::vector<T> H5Reader::read_vector<T>(const std::string&, std::size_t) const;                             \
  template Array2<T> H5Reader::read_matrix<T>(const std::string&) const;                                               \
  template Array2<T> H5Reader::read_matrix<T>(const std::string&, std::size_t, std::size_t) const;
VS_H5_READERS(double)
VS_H5_READERS(float)
VS_H5_READERS(std::int32_t)
VS_H5_READERS(std::int64_t)
#undef VS_H5_READERS

std::int64_t H5Reader::open_attr(const std::string& object, const std::string& name) const {
  const std::string obj = absolute(object);
  if (!has(obj)) throw fail(path_, obj, "missing object (looking for its attribute '" + name + "')");
  Hid o(H5Oopen(file_, obj.c_str(), H5P_DEFAULT), H5Oclose);
  if (!o.ok() || H5Aexists(o, name.c_str()) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    throw fail(path_, obj, "missing attribute '" + name + "'");
  }
  const hid_t attr = H5Aopen(o, name.c_str(), H5P_DEFAULT);
  if (attr < 0) throw fail_hdf5(path_, obj, "cannot open attribute '" + name + "'");
  return attr;
}

namespace {

// Reads a numeric attribute as T values, checking the type and (when one is required) a single value.
template <H5Scalar T>
std::vector<T> read_numeric_attr(const std::string& file, const std::string& object, hid_t attr,
                                 const std::string& name, bool single) {
  const std::string what = "attribute '" + name + "'";
  Hid space(H5Aget_space(attr), H5Sclose);
  Hid type(H5Aget_type(attr), H5Tclose);
  const hssize_t n = space.ok() ? H5Sget_simple_extent_npoints(space) : -1;
  if (n < 0 || !type.ok()) throw fail_hdf5(file, object, "cannot query " + what);
  if (H5Sget_simple_extent_ndims(space) > 1 || (single && n != 1))
    throw fail(file, object,
               what + " holds " + std::to_string(n) + " values in rank " +
                   std::to_string(H5Sget_simple_extent_ndims(space)) + ", expected " +
                   (single ? "one value" : "a vector"));
  if (!converts_exactly<T>(type))
    throw fail(file, object,
               what + " is stored as " + describe(type) + ", which does not convert exactly to " + H5Type<T>::name);
  std::vector<T> values(static_cast<std::size_t>(n));
  if (n > 0 && H5Aread(attr, H5Type<T>::memory(), values.data()) < 0)
    throw fail_hdf5(file, object, "cannot read " + what);
  return values;
}

} // namespace

double H5Reader::read_double_attr(const std::string& object, const std::string& name) const {
  Hid attr(open_attr(object, name), H5Aclose);
  return read_numeric_attr<double>(path_, absolute(object), attr, name, true)[0];
}

std::int64_t H5Reader::read_int_attr(const std::string& object, const std::string& name) const {
  Hid attr(open_attr(object, name), H5Aclose);
  return read_numeric_attr<std::int64_t>(path_, absolute(object), attr, name, true)[0];
}

std::vector<double> H5Reader::read_doubles_attr(const std::string& object, const std::string& name) const {
  Hid attr(open_attr(object, name), H5Aclose);
  return read_numeric_attr<double>(path_, absolute(object), attr, name, false);
}

std::string H5Reader::read_string_attr(const std::string& object, const std::string& name) const {
  const std::string obj = absolute(object);
  const std::string what = "attribute '" + name + "'";
  Hid attr(open_attr(object, name), H5Aclose);
  Hid space(H5Aget_space(attr), H5Sclose);
  Hid type(H5Aget_type(attr), H5Tclose);
  if (!space.ok() || !type.ok()) throw fail_hdf5(path_, obj, "cannot query " + what);
  if (H5Tget_class(type) != H5T_STRING)
    throw fail(path_, obj, what + " is stored as " + describe(type) + ", expected a string");
  if (H5Sget_simple_extent_npoints(space) != 1)
    throw fail(path_, obj,
               what + " holds " + std::to_string(H5Sget_simple_extent_npoints(space)) + " strings, expected one");
  if (H5Tis_variable_str(type) > 0) {
    char* text = nullptr;
    if (H5Aread(attr, type, &text) < 0) throw fail_hdf5(path_, obj, "cannot read " + what);
    std::string value = text != nullptr ? text : "";
    H5free_memory(text);
    return value;
  }
  std::string value(H5Tget_size(type), '\0');
  if (H5Aread(attr, type, value.data()) < 0) throw fail_hdf5(path_, obj, "cannot read " + what);
  value.resize(std::strlen(value.c_str()));
  if (H5Tget_strpad(type) == H5T_STR_SPACEPAD) value.erase(value.find_last_not_of(' ') + 1);
  return value;
}

} // namespace vs
