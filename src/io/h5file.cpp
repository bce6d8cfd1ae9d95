// RAII layer over the HDF5 C API: handles, the atomic writer and the validating reader.
#include "io/h5file.hpp"

#include <hdf5.h>
#include <hdf5_hl.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <type_traits>
#include <unistd.h>

namespace vs {

static_assert(std::is_same_v<hid_t, std::int64_t>, "h5file.hpp stores HDF5 handles as int64");

namespace {

// Turns off HDF5's printing of its error stack on the calling thread; failures are reported as IoError instead.
void silence_hdf5() {
  thread_local const bool silenced = H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) >= 0;
  (void)silenced;
}

// Before any other HDF5 call (the library starts on the first): no teardown at exit. After an H5Fclose that failed
// (a full disk) HDF5 1.10 keeps the file's identifier but not its object, and its exit handler closed it again and
// crashed; every file is closed (or its partial file deleted) by the RAII types here, so there is nothing to tear down.
[[maybe_unused]] const bool g_hdf5_setup = [] {
  H5dont_atexit();
  silence_hdf5();
  return true;
}();

// The innermost description on HDF5's error stack (the most specific reason) as one line, clearing the stack: a
// system call's failure is its message (errno), not HDF5's multi-line dump of the call.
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
  if (const auto at = reason.find("errno = "); at != std::string::npos) {
    const int code = std::atoi(reason.c_str() + at + 8);
    if (code > 0) return std::string(std::strerror(code)) + ", errno = " + std::to_string(code);
  }
  std::string line;
  for (char c : reason) // one line, whatever HDF5 wrote
    if (!std::isspace(static_cast<unsigned char>(c)))
      line += c;
    else if (!line.empty() && line.back() != ' ')
      line += ' ';
  while (!line.empty() && line.back() == ' ') line.pop_back();
  return line.empty() ? "unknown HDF5 error" : line;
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

// The creation properties of a 1-D dataset of `count` values: chunked, shuffled and deflated as `layout` says, and
// filled with *fill (of memory type `type`) where nothing is written.
Hid creation_plist(const std::string& file, const std::string& obj, const Chunking& layout, std::size_t count,
                   hid_t type = -1, const void* fill = nullptr) {
  if (layout.deflate < 0 || layout.deflate > 9)
    throw fail(file, obj, "deflate level " + std::to_string(layout.deflate) + " is not in 0..9");
  Hid dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!dcpl.ok() ||
      (fill != nullptr && (H5Pset_fill_value(dcpl, type, fill) < 0 || H5Pset_fill_time(dcpl, H5D_FILL_TIME_IFSET) < 0)))
    throw fail_hdf5(file, obj, "cannot describe the dataset");
  if (layout.chunk > 0 && count > 0) {
    const hsize_t chunk = std::min<hsize_t>(layout.chunk, count);
    if (H5Pset_chunk(dcpl, 1, &chunk) < 0 || (layout.deflate > 0 && layout.shuffle && H5Pset_shuffle(dcpl) < 0) ||
        (layout.deflate > 0 && H5Pset_deflate(dcpl, layout.deflate) < 0))
      throw fail_hdf5(file, obj, "cannot set chunking");
  }
  return dcpl;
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
  if (file_ < 0) { // HDF5 may have made the file before it failed to write the superblock (a full disk)
    const IoError e = fail_hdf5(path_, partial_, "cannot create the partial file");
    std::remove(partial_.c_str());
    throw e;
  }
}

H5Writer::~H5Writer() {
  close_datasets();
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
  const std::vector<hsize_t> hdims(dims.begin(), dims.end());
  Hid space(H5Screate_simple(static_cast<int>(hdims.size()), hdims.data(), nullptr), H5Sclose);
  if (!space.ok()) throw fail_hdf5(path_, obj, "cannot describe the dataset");
  const Hid dcpl = creation_plist(path_, obj, hdims.size() == 1 ? layout : Chunking{}, count);
  const Hid lcpl = intermediate_groups();
  Hid dset(H5Dcreate2(file(), obj.c_str(), H5Type<T>::stored(), space, lcpl, dcpl, H5P_DEFAULT), H5Dclose);
  if (!dset.ok()) throw fail_hdf5(path_, obj, "cannot create the dataset");
  if (count > 0 && H5Dwrite(dset, H5Type<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw fail_hdf5(path_, obj, "cannot write the dataset");
}

void H5Writer::write_strings(const std::string& name, const std::vector<std::string>& v) {
  create_strings(name, v.size());
  write_string_slab(name, 0, v);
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

template <H5Scalar T>
void H5Writer::create_vector(const std::string& name, std::size_t length, const Chunking& layout, T fill) {
  const std::string obj = absolute(name);
  if (obj == "/") throw fail(path_, obj, "a dataset needs a name");
  const hsize_t n = length;
  Hid space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  if (!space.ok()) throw fail_hdf5(path_, obj, "cannot describe the dataset");
  const Hid dcpl = creation_plist(path_, obj, layout, length, H5Type<T>::memory(), fill == T{} ? nullptr : &fill);
  const Hid lcpl = intermediate_groups();
  Hid dset(H5Dcreate2(file(), obj.c_str(), H5Type<T>::stored(), space, lcpl, dcpl, H5P_DEFAULT), H5Dclose);
  if (!dset.ok()) throw fail_hdf5(path_, obj, "cannot create the dataset");
}

namespace {

// Selects elements [offset, offset + count) of a 1-D dataset's file space; the memory space of count values.
std::pair<Hid, Hid> slab_spaces(const std::string& file, const std::string& obj, hid_t dset, std::size_t offset,
                                std::size_t count) {
  Hid fspace(H5Dget_space(dset), H5Sclose);
  if (!fspace.ok() || H5Sget_simple_extent_ndims(fspace) != 1) throw fail(file, obj, "is not a 1-D dataset");
  hsize_t length = 0;
  H5Sget_simple_extent_dims(fspace, &length, nullptr);
  if (offset > length || count > length - offset)
    throw fail(file, obj,
               "elements [" + std::to_string(offset) + ", " + std::to_string(offset + count) + ") outside its " +
                   std::to_string(length));
  const hsize_t start = offset, n = count;
  if (H5Sselect_hyperslab(fspace, H5S_SELECT_SET, &start, nullptr, &n, nullptr) < 0)
    throw fail_hdf5(file, obj, "cannot select elements");
  Hid mspace(H5Screate_simple(1, &n, nullptr), H5Sclose);
  return {std::move(fspace), std::move(mspace)};
}

} // namespace

template <H5Scalar T>
void H5Writer::write_slab(const std::string& name, std::size_t offset, std::span<const T> values) {
  const std::string obj = absolute(name);
  if (values.empty()) return;
  const hid_t dset = slab_dataset(obj);
  const auto [fspace, mspace] = slab_spaces(path_, obj, dset, offset, values.size());
  if (H5Dwrite(dset, H5Type<T>::memory(), mspace, fspace, H5P_DEFAULT, values.data()) < 0)
    throw fail_hdf5(path_, obj, "cannot write the dataset");
}

void H5Writer::create_strings(const std::string& name, std::size_t length) {
  const std::string obj = absolute(name);
  if (obj == "/") throw fail(path_, obj, "a dataset needs a name");
  const hsize_t n = length;
  Hid space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  Hid type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  const Hid lcpl = intermediate_groups();
  Hid dset(H5Dcreate2(file(), obj.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!dset.ok()) throw fail_hdf5(path_, obj, "cannot create the dataset");
}

void H5Writer::write_string_slab(const std::string& name, std::size_t offset, const std::vector<std::string>& values) {
  const std::string obj = absolute(name);
  if (values.empty()) return;
  std::vector<const char*> ptrs;
  for (const std::string& s : values) {
    if (s.find('\0') != std::string::npos) throw fail(path_, obj, "a string contains a NUL character");
    ptrs.push_back(s.c_str());
  }
  const hid_t dset = slab_dataset(obj);
  Hid type(H5Dget_type(dset), H5Tclose);
  const auto [fspace, mspace] = slab_spaces(path_, obj, dset, offset, values.size());
  if (H5Dwrite(dset, type, mspace, fspace, H5P_DEFAULT, ptrs.data()) < 0)
    throw fail_hdf5(path_, obj, "cannot write the dataset");
}

template <H5Scalar T>
void H5Writer::create_matrix(const std::string& name, std::size_t rows, std::size_t cols, T fill) {
  const std::string obj = absolute(name);
  if (obj == "/") throw fail(path_, obj, "a dataset needs a name");
  const hsize_t dims[2] = {rows, cols};
  Hid space(H5Screate_simple(2, dims, nullptr), H5Sclose);
  if (!space.ok()) throw fail_hdf5(path_, obj, "cannot describe the dataset");
  const Hid dcpl = creation_plist(path_, obj, {}, rows * cols, H5Type<T>::memory(), fill == T{} ? nullptr : &fill);
  const Hid lcpl = intermediate_groups();
  Hid dset(H5Dcreate2(file(), obj.c_str(), H5Type<T>::stored(), space, lcpl, dcpl, H5P_DEFAULT), H5Dclose);
  if (!dset.ok()) throw fail_hdf5(path_, obj, "cannot create the dataset");
}

template <H5Scalar T>
void H5Writer::write_row_slab(const std::string& name, std::size_t row, std::size_t col, std::span<const T> values) {
  const std::string obj = absolute(name);
  if (values.empty()) return;
  const hid_t dset = slab_dataset(obj);
  Hid fspace(H5Dget_space(dset), H5Sclose);
  hsize_t dims[2] = {0, 0};
  if (!fspace.ok() || H5Sget_simple_extent_ndims(fspace) != 2) throw fail(path_, obj, "is not a 2-D dataset");
  H5Sget_simple_extent_dims(fspace, dims, nullptr);
  if (row >= dims[0] || col > dims[1] || values.size() > dims[1] - col)
    throw fail(path_, obj,
               "row " + std::to_string(row) + ", columns [" + std::to_string(col) + ", " +
                   std::to_string(col + values.size()) + ") outside its " +
                   shape_text(std::span<const hsize_t>(dims, 2)));
  const hsize_t start[2] = {row, col}, count[2] = {1, values.size()};
  const hsize_t n = values.size();
  Hid mspace(H5Screate_simple(1, &n, nullptr), H5Sclose);
  if (H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, count, nullptr) < 0 ||
      H5Dwrite(dset, H5Type<T>::memory(), mspace, fspace, H5P_DEFAULT, values.data()) < 0)
    throw fail_hdf5(path_, obj, "cannot write the dataset");
}

#define VS_H5_SLAB_WRITERS(T)                                                                                          \
  template void H5Writer::create_vector<T>(const std::string&, std::size_t, const Chunking&, T);                       \
  template void H5Writer::write_slab<T>(const std::string&, std::size_t, std::span<const T>);                          \
  template void H5Writer::create_matrix<T>(const std::string&, std::size_t, std::size_t, T);                           \
  template void H5Writer::write_row_slab<T>(const std::string&, std::size_t, std::size_t, std::span<const T>);
VS_H5_SLAB_WRITERS(double)
VS_H5_SLAB_WRITERS(float)
VS_H5_SLAB_WRITERS(std::int32_t)
VS_H5_SLAB_WRITERS(std::int64_t)
#undef VS_H5_SLAB_WRITERS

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

void H5Writer::copy_object(const H5Reader& from, const std::string& object) {
  const std::string obj = absolute(object);
  if (!exists(from.file_, obj)) throw fail(from.path(), obj, "missing object");
  const Hid lcpl = intermediate_groups();
  if (H5Ocopy(from.file_, obj.c_str(), file(), obj.c_str(), H5P_DEFAULT, lcpl) < 0)
    throw fail_hdf5(path_, obj, "cannot copy from " + from.path());
}

void H5Writer::copy_attrs(const H5Reader& from, const std::string& object, const std::vector<std::string>& skip) {
  const std::string obj = absolute(object);
  if (!exists(from.file_, obj)) throw fail(from.path(), obj, "missing object");
  Hid src(H5Oopen(from.file_, obj.c_str(), H5P_DEFAULT), H5Oclose);
  Hid dst(open_object(obj), H5Oclose);
  H5O_info_t info;
  if (!src.ok() || H5Oget_info2(src, &info, H5O_INFO_NUM_ATTRS) < 0)
    throw fail_hdf5(from.path(), obj, "cannot list the attributes");
  for (hsize_t i = 0; i < info.num_attrs; ++i) {
    Hid attr(H5Aopen_by_idx(src, ".", H5_INDEX_NAME, H5_ITER_INC, i, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!attr.ok()) throw fail_hdf5(from.path(), obj, "cannot open an attribute");
    const ssize_t len = H5Aget_name(attr, 0, nullptr);
    std::string name(static_cast<std::size_t>(std::max<ssize_t>(len, 0)), '\0');
    H5Aget_name(attr, name.size() + 1, name.data());
    if (std::find(skip.begin(), skip.end(), name) != skip.end()) continue;
    Hid type(H5Aget_type(attr), H5Tclose);
    Hid space(H5Aget_space(attr), H5Sclose);
    Hid mtype(H5Tget_native_type(type, H5T_DIR_ASCEND), H5Tclose);
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    std::vector<unsigned char> buf(static_cast<std::size_t>(std::max<hssize_t>(n, 1)) * H5Tget_size(mtype));
    if (n > 0 && H5Aread(attr, mtype, buf.data()) < 0)
      throw fail_hdf5(from.path(), obj, "cannot read attribute " + name);
    write_attr(path_, obj, dst, name, type, mtype, space, buf.data());
    if (H5Tis_variable_str(type) > 0) H5Dvlen_reclaim(mtype, space, H5P_DEFAULT, buf.data());
  }
}

void H5Writer::set_provenance(const std::string& schema) {
  set_string_attr("/", "schema", schema);
  set_string_attr("/", "program", "vibrosweep");
  set_string_attr("/", "program_version", VIBROSWEEP_VERSION);
}

std::int64_t H5Writer::slab_dataset(const std::string& obj) {
  if (const auto it = open_.find(obj); it != open_.end()) return it->second;
  // 16 MB of chunk cache, fully written chunks evicted first: slabs that fill a chunk in pieces compress it once.
  Hid dapl(H5Pcreate(H5P_DATASET_ACCESS), H5Pclose);
  if (!dapl.ok() || H5Pset_chunk_cache(dapl, 1021, std::size_t{16} << 20, 1.0) < 0)
    throw fail_hdf5(path_, obj, "cannot set the chunk cache");
  const hid_t id = H5Dopen2(file(), obj.c_str(), dapl);
  if (id < 0) throw fail_hdf5(path_, obj, "cannot open the dataset");
  open_.emplace(obj, id);
  return id;
}

void H5Writer::close_datasets() {
  for (const auto& [name, id] : open_) H5Dclose(id);
  open_.clear();
}

void H5Writer::finish(std::int64_t complete) {
  close_datasets();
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

namespace {

// The dataset at obj (an absolute path), or an IoError naming it: missing, or not a dataset.
Hid open_dataset(const std::string& path, hid_t file, const std::string& obj) {
  if (!exists(file, obj)) throw fail(path, obj, "missing dataset");
  Hid dset(H5Oopen(file, obj.c_str(), H5P_DEFAULT), H5Oclose);
  if (!dset.ok()) throw fail_hdf5(path, obj, "cannot open");
  if (H5Iget_type(dset) != H5I_DATASET) throw fail(path, obj, "is not a dataset");
  return dset;
}

// The dimensions of an open dataset.
std::vector<hsize_t> dims_of(const std::string& path, const std::string& obj, hid_t dset) {
  Hid space(H5Dget_space(dset), H5Sclose);
  const int rank = space.ok() ? H5Sget_simple_extent_ndims(space) : -1;
  if (rank < 0) throw fail_hdf5(path, obj, "cannot query the dataset");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return dims;
}

// The NAME that netCDF-4 (and h5netcdf) give the dataset of a dimension without a coordinate variable.
std::string netcdf_dimension_name(std::size_t length) {
  char digits[32];
  std::snprintf(digits, sizeof digits, "%10zu", length);
  return std::string("This is a netCDF dimension but not a netCDF variable.") + digits;
}

} // namespace

bool H5Writer::has(const std::string& object) const {
  return exists(file(), object);
}

std::vector<std::size_t> H5Writer::shape(const std::string& dataset) const {
  const std::string obj = absolute(dataset);
  const Hid dset = open_dataset(path_, file(), obj);
  const std::vector<hsize_t> dims = dims_of(path_, obj, dset);
  return std::vector<std::size_t>(dims.begin(), dims.end());
}

void H5Writer::make_dimension_scale(const std::string& dataset, const std::string& dim_name) {
  const std::string obj = absolute(dataset);
  if (dim_name.empty() || dim_name.find('\0') != std::string::npos)
    throw fail(path_, obj, "invalid dimension name '" + dim_name + "'");
  const Hid dset = open_dataset(path_, file(), obj);
  const std::size_t rank = dims_of(path_, obj, dset).size();
  if (rank != 1) throw fail(path_, obj, "has rank " + std::to_string(rank) + "; a dimension scale must be 1-D");
  if (H5DSis_scale(dset) > 0) throw fail(path_, obj, "is already a dimension scale");
  H5Eclear2(H5E_DEFAULT);
  if (H5DSset_scale(dset, dim_name.c_str()) < 0)
    throw fail_hdf5(path_, obj, "cannot make it the dimension scale '" + dim_name + "'");
}

void H5Writer::attach_dimension_scale(const std::string& dataset, const std::string& scale, unsigned axis) {
  const std::string obj = absolute(dataset), sc = absolute(scale);
  const std::string what = "dimension scale '" + sc + "'";
  if (obj == sc) throw fail(path_, obj, "cannot be attached to itself as a dimension scale");
  const Hid dset = open_dataset(path_, file(), obj);
  const Hid sdset = open_dataset(path_, file(), sc);
  if (H5DSis_scale(sdset) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    throw fail(path_, obj, "cannot attach '" + sc + "': it is not a dimension scale");
  }
  const std::vector<hsize_t> dims = dims_of(path_, obj, dset), sdims = dims_of(path_, sc, sdset);
  if (axis >= dims.size())
    throw fail(path_, obj,
               "has rank " + std::to_string(dims.size()) + ": no axis " + std::to_string(axis) + " for " + what);
  if (sdims.size() != 1 || dims[axis] != sdims[0])
    throw fail(path_, obj,
               "axis " + std::to_string(axis) + " has " + std::to_string(dims[axis]) + " values, " + what + " has " +
                   (sdims.size() == 1 ? std::to_string(sdims[0]) : "rank " + std::to_string(sdims.size())));
  if (H5DSattach_scale(dset, sdset, axis) < 0)
    throw fail_hdf5(path_, obj, "cannot attach " + what + " to axis " + std::to_string(axis));
}

void H5Writer::make_dimension(const std::string& name, std::size_t length) {
  const std::string obj = absolute(name);
  if (obj == "/") throw fail(path_, obj, "a dimension needs a name");
  if (exists(file(), obj)) throw fail(path_, obj, "already exists; cannot create a dimension there");
  const hsize_t n = length;
  Hid space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  if (!space.ok()) throw fail_hdf5(path_, obj, "cannot describe the dimension");
  const Hid lcpl = intermediate_groups();
  Hid dset(H5Dcreate2(file(), obj.c_str(), H5T_IEEE_F32BE, space, lcpl, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!dset.ok()) throw fail_hdf5(path_, obj, "cannot create the dimension's dataset");
  if (H5DSset_scale(dset, netcdf_dimension_name(length).c_str()) < 0)
    throw fail_hdf5(path_, obj, "cannot mark it as a dimension");
}

void H5Writer::set_cf_attrs(const std::string& object, const std::string& units, const std::string& long_name) {
  if (!exists(file(), object)) throw fail(path_, absolute(object), "missing object (setting units and long_name)");
  set_string_attr(object, "units", units);
  set_string_attr(object, "long_name", long_name);
}

// ---------------------------------------------------------------------------------------------- H5Reader

H5Reader::H5Reader(std::string path) : path_(std::move(path)) {
  silence_hdf5();
  std::error_code ec;
  const auto st = std::filesystem::status(path_, ec);
  if (!std::filesystem::exists(st)) throw IoError(path_ + ": no such file");
  if (std::filesystem::is_directory(st)) throw IoError(path_ + ": is a directory, not an HDF5 file");
  if (!std::filesystem::is_regular_file(st)) // a FIFO blocked H5Fopen until a writer came
    throw IoError(path_ + ": not a regular file, not an HDF5 file");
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

template <H5Scalar T>
std::vector<T> H5Reader::read_slab(const std::string& name, std::size_t offset, std::size_t count) const {
  const std::string obj = absolute(name);
  if (!has(obj)) throw fail(path_, obj, "missing dataset");
  Hid dset(H5Oopen(file_, obj.c_str(), H5P_DEFAULT), H5Oclose);
  if (!dset.ok() || H5Iget_type(dset) != H5I_DATASET) throw fail(path_, obj, "is not a dataset");
  Hid type(H5Dget_type(dset), H5Tclose);
  if (!type.ok() || !converts_exactly<T>(type))
    throw fail(path_, obj, "is stored as " + describe(type) + ", which does not convert exactly to " + H5Type<T>::name);
  const auto [fspace, mspace] = slab_spaces(path_, obj, dset, offset, count);
  std::vector<T> v(count);
  if (count > 0 && H5Dread(dset, H5Type<T>::memory(), mspace, fspace, H5P_DEFAULT, v.data()) < 0)
    throw fail_hdf5(path_, obj, "cannot read the dataset");
  return v;
}

std::vector<std::size_t> H5Reader::shape(const std::string& name) const {
  const std::string obj = absolute(name);
  if (!has(obj)) throw fail(path_, obj, "missing dataset");
  Hid dset(H5Oopen(file_, obj.c_str(), H5P_DEFAULT), H5Oclose);
  if (!dset.ok() || H5Iget_type(dset) != H5I_DATASET) throw fail(path_, obj, "is not a dataset");
  Hid space(H5Dget_space(dset), H5Sclose);
  const int rank = space.ok() ? H5Sget_simple_extent_ndims(space) : -1;
  if (rank < 0) throw fail_hdf5(path_, obj, "cannot query the dataset");
  std::vector<hsize_t> dims(rank);
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return std::vector<std::size_t>(dims.begin(), dims.end());
}

#define VS_H5_READERS(T)                                                                                               \
  template std::vector<T> H5Reader::read_vector<T>(const std::string&) const;                                          \
  template std::vector<T> H5Reader::read_vector<T>(const std::string&, std::size_t) const;                             \
  template Array2<T> H5Reader::read_matrix<T>(const std::string&) const;                                               \
  template Array2<T> H5Reader::read_matrix<T>(const std::string&, std::size_t, std::size_t) const;                     \
  template std::vector<T> H5Reader::read_slab<T>(const std::string&, std::size_t, std::size_t) const;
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
