// netCDF-4 dimensions of vibrosweep's HDF5 files: H5Writer's dimension-scale methods, annotate_sweep_scales on
// small files laid out as write_sweep_h5 writes them, and the modal, trace and map writers (every axis of every
// dataset labelled, as xarray's h5netcdf engine needs).
#include "io/h5file.hpp"
#include "io/map_scales.hpp"
#include "io/modal_h5.hpp"
#include "io/sweep_scales.hpp"
#include "io/trace_h5.hpp"
#include "kernels/trace.hpp"
#include "model/modes.hpp"
#include "model/param_input.hpp"
#include "model/params.hpp"
#include "sweep/sweep.hpp"

#include "support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <hdf5_hl.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <numeric>
#include <string>
#include <vector>

namespace vs {
namespace {

namespace fs = std::filesystem;

using test::io_error;
using test::TempDir;

using H5Scales = TempDir;
using SweepScalesTest = TempDir;

// Read-only DS queries on a committed file through the HDF5 C API.
class Scales {
public:
  explicit Scales(const std::string& path) : file_(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {
    EXPECT_GE(file_, 0) << path;
  }
  ~Scales() {
    if (file_ >= 0) H5Fclose(file_);
  }
  Scales(const Scales&) = delete;
  Scales& operator=(const Scales&) = delete;

  bool is_scale(const std::string& dataset) const {
    const hid_t d = H5Dopen2(file_, dataset.c_str(), H5P_DEFAULT);
    if (d < 0) return false;
    const bool yes = H5DSis_scale(d) > 0;
    H5Dclose(d);
    return yes;
  }

  // The NAME of a dimension scale ("" if none).
  std::string scale_name(const std::string& dataset) const {
    const hid_t d = H5Dopen2(file_, dataset.c_str(), H5P_DEFAULT);
    if (d < 0) return "";
    std::string name(256, '\0');
    const ssize_t n = H5DSget_scale_name(d, name.data(), name.size());
    H5Dclose(d);
    name.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
    return name;
  }

  // The dimensions of a dataset.
  std::vector<std::size_t> shape(const std::string& dataset) const {
    const hid_t d = H5Dopen2(file_, dataset.c_str(), H5P_DEFAULT);
    if (d < 0) return {};
    const hid_t space = H5Dget_space(d);
    std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(0, H5Sget_simple_extent_ndims(space))));
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    H5Sclose(space);
    H5Dclose(d);
    return std::vector<std::size_t>(dims.begin(), dims.end());
  }

  // Whether scale is attached to axis of dataset, and is the only scale there.
  bool attached(const std::string& dataset, const std::string& scale, unsigned axis) const {
    const hid_t d = H5Dopen2(file_, dataset.c_str(), H5P_DEFAULT), s = H5Dopen2(file_, scale.c_str(), H5P_DEFAULT);
    const bool yes = d >= 0 && s >= 0 && H5DSis_attached(d, s, axis) > 0 && H5DSget_num_scales(d, axis) == 1;
    if (d >= 0) H5Dclose(d);
    if (s >= 0) H5Dclose(s);
    return yes;
  }

  // "path axis a" of every axis of every non-scale dataset that has no dimension scale: what xarray rejects.
  std::vector<std::string> unlabelled() const {
    std::vector<std::string> out;
    H5Ovisit(
        file_, H5_INDEX_NAME, H5_ITER_NATIVE,
        [](hid_t root, const char* name, const H5O_info_t* info, void* data) -> herr_t {
          if (info->type != H5O_TYPE_DATASET) return 0;
          const hid_t d = H5Dopen2(root, name, H5P_DEFAULT);
          if (H5DSis_scale(d) <= 0) {
            const hid_t space = H5Dget_space(d);
            const int rank = H5Sget_simple_extent_ndims(space);
            H5Sclose(space);
            for (int a = 0; a < rank; ++a)
              if (H5DSget_num_scales(d, static_cast<unsigned>(a)) != 1)
                static_cast<std::vector<std::string>*>(data)->push_back(std::string("/") + name + " axis " +
                                                                        std::to_string(a));
          }
          H5Dclose(d);
          return 0;
        },
        &out);
    return out;
  }

private:
  hid_t file_;
};

// The string attribute name of object, read with H5Reader.
std::string attr(const std::string& path, const std::string& object, const std::string& name) {
  return H5Reader(path).read_string_attr(object, name);
}

TEST_F(H5Scales, DimensionWithoutCoordinateIsStoredAsNetcdfDoes) {
  const std::string path = file("d.h5");
  H5Writer w(path);
  w.make_dimension("/mode", 4);
  w.make_dimension("/g/empty", 0);
  w.write_matrix("/eta", std::vector<double>(12, 1.0), 3, 4);
  w.write_vector("/g/none", std::vector<double>{});
  w.write_vector("/t", std::vector<double>{0, 1, 2});
  w.make_dimension_scale("/t", "t");
  w.attach_dimension_scale("/eta", "/t", 0);
  w.attach_dimension_scale("/eta", "/mode", 1);
  w.attach_dimension_scale("/g/none", "/g/empty", 0);
  EXPECT_TRUE(w.has("/mode"));
  EXPECT_FALSE(w.has("/nothing/here"));
  EXPECT_EQ(w.shape("/eta"), (std::vector<std::size_t>{3, 4}));
  w.commit();

  const Scales s(path);
  EXPECT_TRUE(s.is_scale("/mode"));
  // h5netcdf and netCDF-C: "%s%10d" of this sentence and the length, as a fixed-length string.
  EXPECT_EQ(s.scale_name("/mode"), "This is a netCDF dimension but not a netCDF variable.         4");
  EXPECT_EQ(s.scale_name("/g/empty"), "This is a netCDF dimension but not a netCDF variable.         0");
  EXPECT_EQ(s.scale_name("/t"), "t");
  EXPECT_TRUE(s.attached("/eta", "/t", 0));
  EXPECT_TRUE(s.attached("/eta", "/mode", 1));
  EXPECT_TRUE(s.attached("/g/none", "/g/empty", 0));
  EXPECT_EQ(s.unlabelled(), std::vector<std::string>{});

  const H5Reader r(path);
  EXPECT_EQ(r.read_string_attr("/mode", "CLASS"), "DIMENSION_SCALE");
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t d = H5Dopen2(f, "/mode", H5P_DEFAULT);
  hid_t t = H5Dget_type(d);
  EXPECT_EQ(H5Tequal(t, H5T_IEEE_F32BE), 1); // h5netcdf's ">f4"
  hid_t space = H5Dget_space(d);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space, &n, nullptr);
  EXPECT_EQ(n, 4u);
  EXPECT_EQ(H5Dget_storage_size(d), 0u); // never written
  H5Sclose(space);
  H5Tclose(t);
  H5Dclose(d);
  H5Fclose(f);
}

TEST_F(H5Scales, ErrorsNameTheFileTheObjectAndTheReason) {
  const std::string path = file("e.h5");
  H5Writer w(path);
  w.write_vector("/x", std::vector<double>{1, 2, 3});
  w.write_vector("/plain", std::vector<double>{1, 2, 3});
  w.write_matrix("/m", std::vector<double>(6, 0.0), 2, 3);
  w.make_dimension_scale("/x", "x");
  const auto has = [](const std::string& msg, const std::string& part) {
    EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' not in: " << msg;
  };
  std::string msg = io_error([&] { w.attach_dimension_scale("/m", "/x", 0); });
  has(msg, path), has(msg, "/m"), has(msg, "axis 0 has 2 values"), has(msg, "'/x' has 3");
  msg = io_error([&] { w.attach_dimension_scale("/m", "/x", 2); });
  has(msg, "/m"), has(msg, "rank 2"), has(msg, "no axis 2");
  msg = io_error([&] { w.attach_dimension_scale("/m", "/plain", 1); });
  has(msg, path), has(msg, "/m"), has(msg, "'/plain': it is not a dimension scale");
  msg = io_error([&] { w.attach_dimension_scale("/missing", "/x", 0); });
  has(msg, path), has(msg, "/missing"), has(msg, "missing dataset");
  msg = io_error([&] { w.attach_dimension_scale("/m", "/nowhere/x", 0); });
  has(msg, "/nowhere/x"), has(msg, "missing dataset");
  msg = io_error([&] { w.attach_dimension_scale("/x", "/x", 0); });
  has(msg, "/x"), has(msg, "itself");
  msg = io_error([&] { w.make_dimension_scale("/m", "m"); });
  has(msg, path), has(msg, "/m"), has(msg, "rank 2");
  msg = io_error([&] { w.make_dimension_scale("/x", "x"); });
  has(msg, "/x"), has(msg, "already a dimension scale");
  msg = io_error([&] { w.make_dimension_scale("/plain", ""); });
  has(msg, "/plain"), has(msg, "invalid dimension name");
  msg = io_error([&] { w.make_dimension("/plain", 3); });
  has(msg, path), has(msg, "/plain"), has(msg, "already exists");
  msg = io_error([&] { w.set_cf_attrs("/nothing", "m", "length"); });
  has(msg, path), has(msg, "/nothing"), has(msg, "missing object");
  msg = io_error([&] { w.shape("/nothing"); });
  has(msg, "/nothing"), has(msg, "missing dataset");
  EXPECT_FALSE(w.has("/nothing")); // no group was created on the way
  w.set_cf_attrs("/x", "1", "excitation frequency");
  w.commit();
  EXPECT_EQ(attr(path, "/x", "units"), "1");
  EXPECT_EQ(attr(path, "/x", "long_name"), "excitation frequency");
}

// The datasets write_sweep_h5 writes for lanes = rows * n lanes: the base set, the analysis (bands), the
// multistart and chain sets and --precision auto, each when asked for.
struct SweepFile {
  std::size_t n = 5, rows = 1, impacts = 7, bands = 2, chains = 1, blocks = 3;
  bool analysis = true, multistart = false, precision = false;
  bool omega_per_lane = true; ///< /omega_star with one value per lane (else the n frequencies)

  void write(H5Writer& w) const {
    const std::size_t lanes = rows * n;
    const auto d = [](std::size_t k) { return std::vector<double>(k, 0.5); };
    const auto i32 = [](std::size_t k) { return std::vector<std::int32_t>(k, 1); };
    const auto i64 = [](std::size_t k) { return std::vector<std::int64_t>(k, 2); };
    std::vector<double> omega;
    for (std::size_t r = 0; r < (omega_per_lane ? rows : 1); ++r)
      for (std::size_t i = 0; i < n; ++i) omega.push_back(0.5 + 0.25 * static_cast<double>(i));
    w.write_vector("/omega_star", omega);
    std::vector<std::int64_t> offsets(lanes + 1, 0);
    offsets.back() = static_cast<std::int64_t>(impacts);
    w.write_vector("/impacts/offsets", offsets);
    const Chunking big{.chunk = 1 << 16, .deflate = 1, .shuffle = true};
    for (const char* name : {"/impacts/time_star", "/impacts/impulse_star", "/impacts/duration_star"})
      w.write_vector(name, d(impacts), big);
    w.write_vector("/lane_status", i32(lanes));
    w.write_vector("/switches", i64(lanes));
    if (analysis) {
      for (const char* name : {"/period", "/impacts_per_cycle", "/label_code", "/bifurcation_flag", "/grazing_flag"})
        w.write_vector(name, i32(lanes));
      w.write_strings("/label", std::vector<std::string>(lanes, "P-1, 1 impact"));
      for (const char* name :
           {"/lyapunov_max", "/lyapunov_err", "/lyapunov_benettin", "/floquet_max", "/floquet_arg", "/graze_approach"})
        w.write_vector(name, d(lanes));
      w.write_vector("/bands/omega_lo", d(bands));
      w.write_vector("/bands/omega_hi", d(bands));
      for (const char* name : {"/bands/label_code", "/bands/period", "/bands/impacts_per_cycle", "/bands/lanes"})
        w.write_vector(name, i32(bands));
      w.write_strings("/bands/label", std::vector<std::string>(bands, "P-1"));
    }
    if (precision) {
      w.write_vector("/precision_used", i32(lanes));
      w.write_vector("/precision_auto/sample_lane", i64(blocks));
      w.write_vector("/precision_auto/sample_error", d(blocks));
      w.write_vector("/precision_auto/block_float", i32(blocks));
      w.set_double_attr("/precision_auto", "accuracy", 1e-4);
    }
    w.set_int_attr("/modes_auto", "chosen", 8); // a group of attributes only
    for (const char* name : {"/lanes/chain_index", "/lanes/start_index", "/lanes/frequency_index"})
      w.write_vector(name, i32(lanes));
    if (chains > 1) {
      std::vector<double> v(chains);
      std::iota(v.begin(), v.end(), 0.01);
      w.write_vector("/lanes/chain_values", v);
    }
    if (multistart) {
      w.write_vector("/starts/attractor", i32(lanes));
      w.write_vector("/starts/basin_fraction", d(lanes));
      w.write_vector("/starts/attractor_count", i32(chains * n));
    }
  }

  SweepScales scales() const {
    SweepScales s;
    s.frequencies = n, s.rows = rows;
    s.chain_key = chains > 1 ? "damping.xi1" : "";
    return s;
  }
};

// The root's per-lane datasets of a full SweepFile.
const char* const kRootPerLane[] = {"/lane_status",       "/switches",     "/period",        "/impacts_per_cycle",
                                    "/label_code",        "/label",        "/lyapunov_max",  "/lyapunov_err",
                                    "/lyapunov_benettin", "/floquet_max",  "/floquet_arg",   "/bifurcation_flag",
                                    "/graze_approach",    "/grazing_flag", "/precision_used"};

// Checks the group datasets that do not depend on rows.
void expect_groups(const Scales& s, const std::string& path) {
  EXPECT_TRUE(s.attached("/impacts/offsets", "/impacts/lane_edge", 0));
  for (const char* name : {"/impacts/time_star", "/impacts/impulse_star", "/impacts/duration_star"}) {
    EXPECT_TRUE(s.attached(name, "/impacts/impact", 0)) << name;
    EXPECT_EQ(attr(path, name, "units"), "1") << name;
  }
  for (const char* name : {"/bands/omega_lo", "/bands/omega_hi", "/bands/label_code", "/bands/period",
                           "/bands/impacts_per_cycle", "/bands/lanes", "/bands/label"})
    EXPECT_TRUE(s.attached(name, "/bands/band", 0)) << name;
  EXPECT_FALSE(H5Reader(path).has_attr("/bands/label", "units")); // strings: a long_name only
  EXPECT_FALSE(attr(path, "/bands/label", "long_name").empty());
}

// Writes f's datasets, annotates them as the sweep writer does, and commits.
void write_annotated(const std::string& path, const SweepFile& f) {
  H5Writer w(path);
  f.write(w);
  annotate_sweep_scales(w, f.scales());
  w.commit();
}

TEST_F(SweepScalesTest, OneRowUsesOmegaStarAsTheLaneCoordinate) {
  const std::string path = file("s1.h5");
  SweepFile f;
  f.precision = true;
  write_annotated(path, f);
  const Scales s(path);
  EXPECT_EQ(s.unlabelled(), std::vector<std::string>{});
  EXPECT_TRUE(s.is_scale("/omega_star"));
  EXPECT_EQ(s.scale_name("/omega_star"), "omega_star");
  EXPECT_FALSE(H5Reader(path).has("/lane"));
  for (const char* name : kRootPerLane) {
    EXPECT_TRUE(s.attached(name, "/omega_star", 0)) << name;
    EXPECT_FALSE(H5Reader(path).has_attr(name, "coordinates")) << name;
  }
  for (const char* name : {"/lanes/chain_index", "/lanes/start_index", "/lanes/frequency_index"})
    EXPECT_TRUE(s.attached(name, "/omega_star", 0)) << name;
  expect_groups(s, path);
  for (const char* name :
       {"/precision_auto/sample_lane", "/precision_auto/sample_error", "/precision_auto/block_float"})
    EXPECT_TRUE(s.attached(name, "/precision_auto/block", 0)) << name;
  EXPECT_EQ(s.shape("/impacts/impact"), std::vector<std::size_t>{7}); // the lengths of their datasets
  EXPECT_EQ(s.shape("/bands/band"), std::vector<std::size_t>{2});
  EXPECT_EQ(s.shape("/precision_auto/block"), std::vector<std::size_t>{3});
  EXPECT_EQ(s.shape("/impacts/lane_edge"), std::vector<std::size_t>{6});
  EXPECT_EQ(attr(path, "/omega_star", "units"), "1");
  EXPECT_EQ(attr(path, "/floquet_arg", "units"), "rad");
  EXPECT_EQ(attr(path, "/lane_status", "units"), "1");
  EXPECT_FALSE(attr(path, "/lyapunov_max", "long_name").empty());
}

TEST_F(SweepScalesTest, ManyRowsUseALaneDimension) {
  const std::string path = file("s4.h5");
  SweepFile f;
  f.rows = 4, f.chains = 2, f.multistart = true; // 2 chains x 2 starts
  write_annotated(path, f);
  const Scales s(path);
  EXPECT_EQ(s.unlabelled(), std::vector<std::string>{});
  EXPECT_TRUE(s.is_scale("/lane"));
  EXPECT_EQ(s.shape("/lane"), std::vector<std::size_t>{20});
  EXPECT_FALSE(s.is_scale("/omega_star"));
  EXPECT_TRUE(s.attached("/omega_star", "/lane", 0)); // one value per lane
  for (const char* name : kRootPerLane) {
    if (!H5Reader(path).has(name)) continue;
    EXPECT_TRUE(s.attached(name, "/lane", 0)) << name;
    EXPECT_EQ(attr(path, name, "coordinates"), "omega_star") << name;
  }
  for (const char* name : {"/lanes/chain_index", "/starts/attractor", "/starts/basin_fraction"}) {
    EXPECT_TRUE(s.attached(name, "/lane", 0)) << name;
    EXPECT_FALSE(H5Reader(path).has_attr(name, "coordinates")) << name;
  }
  EXPECT_TRUE(s.attached("/starts/attractor_count", "/starts/chain_frequency", 0));
  EXPECT_EQ(s.shape("/starts/chain_frequency"), std::vector<std::size_t>{10});
  EXPECT_TRUE(s.is_scale("/lanes/chain_values"));
  EXPECT_EQ(attr(path, "/lanes/chain_values", "units"), "1");
  EXPECT_NE(attr(path, "/lanes/chain_values", "long_name").find("damping.xi1"), std::string::npos);
  EXPECT_EQ(s.shape("/impacts/lane_edge"), std::vector<std::size_t>{21});
  expect_groups(s, path);
}

TEST_F(SweepScalesTest, ManyRowsWithTheFrequencyGridMakeItACoordinate) {
  const std::string path = file("sg.h5");
  SweepFile f;
  f.rows = 3, f.omega_per_lane = false, f.analysis = false;
  write_annotated(path, f);
  const Scales s(path);
  EXPECT_EQ(s.unlabelled(), std::vector<std::string>{});
  EXPECT_TRUE(s.is_scale("/omega_star"));
  EXPECT_TRUE(s.attached("/lane_status", "/lane", 0));
  EXPECT_FALSE(H5Reader(path).has_attr("/lane_status", "coordinates"));
  EXPECT_FALSE(H5Reader(path).has("/bands")); // absent datasets are skipped, no dimension made for them
}

TEST_F(SweepScalesTest, AbsentDatasetsAreSkipped) {
  const std::string path = file("min.h5");
  {
    H5Writer w(path);
    w.write_vector("/omega_star", std::vector<double>{1, 2});
    w.write_vector("/lane_status", std::vector<std::int32_t>{0, 0});
    SweepScales sc;
    sc.frequencies = 2;
    annotate_sweep_scales(w, sc);
    w.commit();
  }
  const Scales s(path);
  EXPECT_EQ(s.unlabelled(), std::vector<std::string>{});
  EXPECT_TRUE(s.attached("/lane_status", "/omega_star", 0));
  EXPECT_FALSE(H5Reader(path).has("/impacts"));
}

TEST_F(SweepScalesTest, LengthsThatDisagreeAreErrorsNamingTheDataset) {
  const std::string path = file("bad.h5");
  SweepFile f;
  {
    H5Writer w(path);
    f.write(w);
    SweepScales sc = f.scales();
    sc.rows = 2; // the file has one row
    const std::string msg = io_error([&] { annotate_sweep_scales(w, sc); });
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("/lane_status"), std::string::npos) << msg;
    EXPECT_NE(msg.find("axis 0 has 5 values, dimension scale '/lane' has 10"), std::string::npos) << msg;
  }
  const std::string path2 = file("bad2.h5");
  H5Writer w2(path2);
  SweepFile g;
  g.analysis = false;
  g.write(w2);
  w2.write_vector("/bands/omega_lo", std::vector<double>(3, 0.0));
  w2.write_vector("/bands/omega_hi", std::vector<double>(4, 0.0)); // a band short
  const std::string msg2 = io_error([&] { annotate_sweep_scales(w2, g.scales()); });
  EXPECT_NE(msg2.find("/bands/omega_hi"), std::string::npos) << msg2;
  EXPECT_NE(msg2.find("axis 0 has 4 values, dimension scale '/bands/band' has 3"), std::string::npos) << msg2;
}

TEST_F(H5Scales, ModalFileLabelsEveryAxis) {
  const std::string path = file("modal.h5");
  Params p = paper2007();
  p.modes = 4;
  const ModeSet ms = solve_modes(p);
  write_modal_h5(path, ms, 11, to_toml(p));
  const Scales s(path);
  EXPECT_EQ(s.unlabelled(), std::vector<std::string>{});
  EXPECT_TRUE(s.is_scale("/x"));
  EXPECT_TRUE(s.attached("/state0/shapes", "/mode_state0", 0));
  EXPECT_TRUE(s.attached("/state1/shapes", "/mode_state1", 0));
  EXPECT_TRUE(s.attached("/state1/shapes", "/x", 1));
  EXPECT_TRUE(s.attached("/state1/gamma", "/mode_state1", 0));
  EXPECT_TRUE(s.attached("/T01", "/mode_state1", 0));
  EXPECT_TRUE(s.attached("/T01", "/mode_state0", 1));
  EXPECT_EQ(attr(path, "/x", "units"), "m");
  EXPECT_EQ(attr(path, "/state0/omega_rad_s", "units"), "rad/s");
  EXPECT_EQ(s.shape("/mode_state0"), std::vector<std::size_t>{4});
  const ModalModel back = read_modal_h5(path); // the scales change nothing the reader checks
  EXPECT_EQ(back.state[1].omega, ms.modal().state[1].omega);
}

TEST_F(H5Scales, TraceFileLabelsEveryAxis) {
  const std::string path = file("trace.h5");
  Params p = paper2007();
  p.modes = 4;
  const ModalModel model = solve_modes(p).modal();
  const LaneSpec lane = lanes_for(p, model.omega1, {2.04})[0];
  KernelConfig cfg;
  cfg.transient = 20, cfg.record = 2;
  const Trace tr = run_trace(model, lane, cfg);
  ASSERT_FALSE(tr.switch_time_star.empty());
  write_trace_h5(path, model, lane, cfg, tr, to_toml(p));
  const Scales s(path);
  EXPECT_EQ(s.unlabelled(), std::vector<std::string>{});
  EXPECT_TRUE(s.is_scale("/time_star"));
  EXPECT_TRUE(s.attached("/gap_star", "/time_star", 0));
  EXPECT_TRUE(s.attached("/eta", "/time_star", 0));
  EXPECT_TRUE(s.attached("/eta_dot", "/mode", 1));
  EXPECT_TRUE(s.attached("/events/to_state", "/events/event", 0));
  EXPECT_TRUE(s.attached("/impacts/impulse_star", "/impacts/impact", 0));
  EXPECT_EQ(s.shape("/events/event"), std::vector<std::size_t>{tr.switch_time_star.size()});
  EXPECT_EQ(attr(path, "/theta", "units"), "rad");
}

TEST_F(H5Scales, MapAxesAreTheCoordinatesOfItsCells) {
  const std::string path = file("map.h5");
  {
    H5Writer w(path);
    w.write_vector("/x", std::vector<double>{1, 2, 3});
    w.write_vector("/y", std::vector<double>{1e6, 2e6});
    for (const char* name : {"/period", "/impacts_per_cycle", "/label_code"})
      w.write_matrix(name, std::vector<std::int32_t>(6, 1), 2, 3);
    for (const char* name : {"/lyapunov_max", "/floquet_max", "/impulse_max"})
      w.write_matrix(name, std::vector<double>(6, 0.1), 2, 3);
    w.write_vector("/modes_propagated", std::vector<std::int32_t>{8, 8});
    annotate_map_scales(w, "contact.k");
    w.commit();
  }
  const Scales s(path);
  EXPECT_EQ(s.unlabelled(), std::vector<std::string>{});
  EXPECT_TRUE(s.attached("/impulse_max", "/y", 0));
  EXPECT_TRUE(s.attached("/impulse_max", "/x", 1));
  EXPECT_TRUE(s.attached("/modes_propagated", "/y", 0));
  EXPECT_EQ(attr(path, "/y", "units"), "N/m");
  EXPECT_NE(attr(path, "/y", "long_name").find("contact.k"), std::string::npos);
  EXPECT_EQ(param_units("excitation.accel").units, "m/s^2");
  EXPECT_EQ(param_units("no.such").units, "");
}

} // namespace
} // namespace vs
