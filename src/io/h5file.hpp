// A small RAII layer over the HDF5 C API: atomic writer and validating reader of vibrosweep's outputs.
#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace vs {

/// An input/output failure; the message names the file and, where there is one, the object.
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The element types of the datasets H5Writer writes and H5Reader reads.
template <class T>
concept H5Scalar =
    std::same_as<T, double> || std::same_as<T, float> || std::same_as<T, std::int32_t> || std::same_as<T, std::int64_t>;

/// A row-major 2-D array: the in-memory form of a 2-D dataset.
template <H5Scalar T> struct Array2 {
  std::size_t rows = 0, cols = 0;
  std::vector<T> data; ///< rows * cols values, row-major

  T operator()(std::size_t r, std::size_t c) const { return data[r * cols + c]; } ///< element (r, c)
};

/// Storage layout of a 1-D dataset: contiguous (chunk = 0) or chunked, optionally deflated.
struct Chunking {
  std::size_t chunk = 0; ///< elements per chunk; 0 stores the dataset contiguously
  int deflate = 0;       ///< gzip level 0..9 applied to chunked datasets (0: none)
  bool shuffle = false;  ///< byte-shuffle each chunk before deflating it (floating point compresses better and faster)
};

/// Fails early with an IoError naming path and reason when path cannot be created by H5Writer:
/// its directory does not exist or is not writable, or path is a directory. Creates nothing.
void check_writable(const std::string& path);

/// Writes a new HDF5 file atomically: everything goes to "<path>.partial-<pid>", which commit() renames
/// to path; a writer destroyed without a commit deletes its partial file.
class H5Writer {
public:
  /// Checks path with check_writable and creates (truncates) the partial file.
  explicit H5Writer(std::string path);
  /// Closes and deletes the partial file unless committed.
  ~H5Writer();
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  /// Writes a 1-D double dataset at a "/a/b/name" path, creating its groups on demand.
  void write_vector(const std::string& name, std::span<const double> v, const Chunking& layout = {});
  /// Writes a 1-D float dataset.
  void write_vector(const std::string& name, std::span<const float> v, const Chunking& layout = {});
  /// Writes a 1-D int32 dataset.
  void write_vector(const std::string& name, std::span<const std::int32_t> v, const Chunking& layout = {});
  /// Writes a 1-D int64 dataset.
  void write_vector(const std::string& name, std::span<const std::int64_t> v, const Chunking& layout = {});

  /// Writes a 1-D dataset of variable-length UTF-8 strings.
  void write_strings(const std::string& name, const std::vector<std::string>& v);
  /// Writes a rows x cols double dataset from row-major values.
  void write_matrix(const std::string& name, std::span<const double> v, std::size_t rows, std::size_t cols);
  /// Writes a rows x cols float dataset from row-major values.
  void write_matrix(const std::string& name, std::span<const float> v, std::size_t rows, std::size_t cols);
  /// Writes a rows x cols int32 dataset from row-major values.
  void write_matrix(const std::string& name, std::span<const std::int32_t> v, std::size_t rows, std::size_t cols);
  /// Writes a rows x cols int64 dataset from row-major values.
  void write_matrix(const std::string& name, std::span<const std::int64_t> v, std::size_t rows, std::size_t cols);

  /// Sets a double attribute on object ("/" is the root; a missing object is created as a group).
  void set_double_attr(const std::string& object, const std::string& name, double value);
  /// Sets an int64 attribute.
  void set_int_attr(const std::string& object, const std::string& name, std::int64_t value);
  /// Sets a variable-length UTF-8 string attribute.
  void set_string_attr(const std::string& object, const std::string& name, const std::string& value);
  /// Sets a 1-D double attribute.
  void set_doubles_attr(const std::string& object, const std::string& name, std::span<const double> values);

  /// Creates a 1-D dataset of `length` values of T, filled with `fill`, to be written in slabs by write_slab.
  template <H5Scalar T>
  void create_vector(const std::string& name, std::size_t length, const Chunking& layout = {}, T fill = T{});
  /// Writes values into elements [offset, offset + size) of a 1-D dataset made by create_vector.
  template <H5Scalar T> void write_slab(const std::string& name, std::size_t offset, std::span<const T> values);
  /// Creates a rows x cols dataset of T filled with `fill`, to be written in row segments by write_row_slab.
  template <H5Scalar T> void create_matrix(const std::string& name, std::size_t rows, std::size_t cols, T fill = T{});
  /// Writes values into row `row`, columns [col, col + size) of a 2-D dataset made by create_matrix.
  template <H5Scalar T>
  void write_row_slab(const std::string& name, std::size_t row, std::size_t col, std::span<const T> values);
  /// Creates a 1-D dataset of `length` variable-length UTF-8 strings (empty until written by write_string_slab).
  void create_strings(const std::string& name, std::size_t length);
  /// Writes strings into elements [offset, offset + size) of a dataset made by create_strings.
  void write_string_slab(const std::string& name, std::size_t offset, const std::vector<std::string>& values);

  /// Copies an object (a group with everything below it, or a dataset) from an open file to the same path here.
  void copy_object(const class H5Reader& from, const std::string& object);
  /// Copies the attributes of an object of an open file onto the same object here, except those named in `skip`.
  void copy_attrs(const class H5Reader& from, const std::string& object, const std::vector<std::string>& skip);

  /// Sets the root attributes schema, program = "vibrosweep" and program_version.
  void set_provenance(const std::string& schema);
  /// Sets the root attribute complete = 1, closes the file and renames it to the final path.
  void commit();
  /// As commit(), but marks the file complete = 0: the output of an interrupted run.
  void commit_incomplete();

  /// Whether an object (group or dataset) exists at a "/a/b/c" path.
  bool has(const std::string& object) const;
  /// The dimensions of a dataset (one entry per axis).
  std::vector<std::size_t> shape(const std::string& dataset) const;
  /// Marks an existing 1-D dataset as the dimension scale dim_name (a netCDF coordinate variable; netCDF readers
  /// such as xarray name the dimension after the dataset, so dim_name should be its last path component).
  void make_dimension_scale(const std::string& dataset, const std::string& dim_name);
  /// Attaches the dimension scale `scale` to axis `axis` of `dataset`; the axis must have the scale's length.
  void attach_dimension_scale(const std::string& dataset, const std::string& scale, unsigned axis);
  /// Creates a netCDF-4 dimension without a coordinate variable at path `name`, as netCDF-4 and h5netcdf store one:
  /// an unwritten float32 dataset of `length` values marked as a scale named "This is a netCDF dimension but not a
  /// netCDF variable." followed by the length in 10 columns.
  void make_dimension(const std::string& name, std::size_t length);
  /// Sets the CF attributes `units` ("1" for nondimensional quantities) and `long_name` of an object.
  void set_cf_attrs(const std::string& object, const std::string& units, const std::string& long_name);

  /// The file being written until commit.
  const std::string& partial_path() const { return partial_; }

private:
  template <H5Scalar T>
  void write_array(const std::string& name, std::span<const T> v, std::span<const std::size_t> dims,
                   const Chunking& layout);
  std::int64_t open_object(const std::string& object); ///< a new handle; groups created on demand
  void finish(std::int64_t complete);
  std::int64_t file() const; ///< the open file, or throws once committed
  /// A dataset written in slabs, kept open until the commit (so its chunks are compressed once, when complete).
  std::int64_t slab_dataset(const std::string& obj);
  void close_datasets(); ///< closes the datasets slab_dataset opened

  std::string path_, partial_;
  std::int64_t file_ = -1;
  std::map<std::string, std::int64_t> open_;
};

/// Reads an HDF5 file read-only; every failure is an IoError naming the file and the object.
class H5Reader {
public:
  /// Opens path, failing if it does not exist or is not an HDF5 file.
  explicit H5Reader(std::string path);
  /// Closes the file.
  ~H5Reader();
  H5Reader(const H5Reader&) = delete;
  H5Reader& operator=(const H5Reader&) = delete;

  /// The file's path.
  const std::string& path() const { return path_; }
  /// Whether an object (group or dataset) exists at a "/a/b/c" path.
  bool has(const std::string& object) const;
  /// Whether object exists and carries an attribute called name.
  bool has_attr(const std::string& object, const std::string& name) const;

  /// Reads a 1-D dataset; its stored type must convert to T exactly.
  template <H5Scalar T> std::vector<T> read_vector(const std::string& name) const;
  /// Reads a 1-D dataset that must hold exactly `expected` values.
  template <H5Scalar T> std::vector<T> read_vector(const std::string& name, std::size_t expected) const;
  /// Reads elements [offset, offset + count) of a 1-D dataset; its stored type must convert to T exactly.
  template <H5Scalar T> std::vector<T> read_slab(const std::string& name, std::size_t offset, std::size_t count) const;
  /// The dimensions of a dataset (one entry per axis).
  std::vector<std::size_t> shape(const std::string& name) const;
  /// Reads a 2-D dataset.
  template <H5Scalar T> Array2<T> read_matrix(const std::string& name) const;
  /// Reads a 2-D dataset that must have the shape rows x cols.
  template <H5Scalar T> Array2<T> read_matrix(const std::string& name, std::size_t rows, std::size_t cols) const;

  /// Reads a floating-point attribute holding one value.
  double read_double_attr(const std::string& object, const std::string& name) const;
  /// Reads an integer attribute holding one value.
  std::int64_t read_int_attr(const std::string& object, const std::string& name) const;
  /// Reads a string attribute (variable- or fixed-length) holding one value.
  std::string read_string_attr(const std::string& object, const std::string& name) const;
  /// Reads a floating-point attribute of any length (a scalar reads as one value).
  std::vector<double> read_doubles_attr(const std::string& object, const std::string& name) const;

private:
  friend class H5Writer;
  template <H5Scalar T> Array2<T> read_array(const std::string& name, int rank, const std::size_t* expected) const;
  std::int64_t open_attr(const std::string& object, const std::string& name) const; ///< a new handle

  std::string path_;
  std::int64_t file_ = -1;
};

} // namespace vs
