// HDF5 layer and modal file: round trips, atomic commit, early path checks, and the reader's validation.
#include "io/h5file.hpp"
#include "io/modal_h5.hpp"
#include "model/modes.hpp"
#include "model/param_input.hpp"
#include "model/params.hpp"

#include "support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <unistd.h>

namespace vs {
namespace {

namespace fs = std::filesystem;

using test::io_error;
using test::TempDir;

using H5File = TempDir;
using H5Modal = TempDir;

TEST_F(H5File, RoundTripsEveryTypeAndAttribute) {
  const std::string path = file("all.h5");
  const std::vector<double> d = {1.5, -2.25, std::numeric_limits<double>::max(), 1e-300};
  const std::vector<float> f = {1.5f, -3.0f, 1e30f};
  const std::vector<std::int32_t> i32 = {1, -2, std::numeric_limits<std::int32_t>::min()};
  const std::vector<std::int64_t> i64 = {7, std::numeric_limits<std::int64_t>::max(), -9};
  std::vector<double> big(100000);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<double>(i % 17);
  const std::vector<double> m23 = {1, 2, 3, 4, 5, 6};
  const std::vector<float> mf = {1, 2, 3, 4};
  const std::vector<std::int32_t> mi32 = {1, 2, 3, 4, 5, 6};
  const std::vector<std::int64_t> mi64 = {-1, -2, -3};
  const std::string text = "a = 1\n[b]\nc = \"π ≈ 3.14\"\n";
  const std::vector<double> vec = {0.5, 0.25, 0.125};
  {
    H5Writer w(path);
    w.write_vector("d", d);
    w.write_vector("/f", f);
    w.write_vector("/ints/i32", i32);
    w.write_vector("/ints/i64", i64);
    w.write_vector("/a/b/c/big", big, {.chunk = 4096, .deflate = 6});
    w.write_vector("/empty", std::vector<double>{});
    w.write_matrix("/m/d", m23, 2, 3);
    w.write_matrix("/m/f", mf, 2, 2);
    w.write_matrix("/m/i32", mi32, 3, 2);
    w.write_matrix("/m/i64", mi64, 1, 3);
    w.set_double_attr("/", "x", 2.5);
    w.set_int_attr("/", "n", -42);
    w.set_string_attr("/", "text", text);
    w.set_doubles_attr("/", "vec", vec);
    w.set_doubles_attr("/", "none", std::vector<double>{});
    w.set_double_attr("/m/d", "scale", 3.0);
    w.set_string_attr("/ints", "unit", "count");
    w.set_int_attr("/new/group", "id", 5);
    w.set_double_attr("/", "x", 3.5); // replaces
    w.commit();
  }
  ASSERT_TRUE(fs::exists(path));
  EXPECT_LT(fs::file_size(path), big.size() * sizeof(double) / 4) << "big was not deflated";

  {
    const H5Reader r(path);
    EXPECT_EQ(r.read_vector<double>("/d"), d);
    EXPECT_EQ(r.read_vector<float>("f"), f);
    EXPECT_EQ(r.read_vector<std::int32_t>("/ints/i32"), i32);
    EXPECT_EQ(r.read_vector<std::int64_t>("/ints/i64"), i64);
    EXPECT_EQ(r.read_vector<double>("/a/b/c/big", big.size()), big);
    EXPECT_TRUE(r.read_vector<double>("/empty").empty());
    const Array2<double> md = r.read_matrix<double>("/m/d", 2, 3);
    EXPECT_EQ(md.data, m23);
    EXPECT_EQ(md(1, 0), 4);
    EXPECT_EQ(r.read_matrix<float>("/m/f").data, mf);
    const Array2<std::int32_t> mi = r.read_matrix<std::int32_t>("/m/i32");
    EXPECT_EQ(mi.rows, 3u);
    EXPECT_EQ(mi.cols, 2u);
    EXPECT_EQ(mi.data, mi32);
    EXPECT_EQ(r.read_matrix<std::int64_t>("/m/i64", 1, 3).data, mi64);

    EXPECT_EQ(r.read_double_attr("/", "x"), 3.5);
    EXPECT_EQ(r.read_int_attr("/", "n"), -42);
    EXPECT_EQ(r.read_string_attr("/", "text"), text);
    EXPECT_EQ(r.read_doubles_attr("/", "vec"), vec);
    EXPECT_TRUE(r.read_doubles_attr("/", "none").empty());
    EXPECT_EQ(r.read_doubles_attr("/", "x"), std::vector<double>{3.5});
    EXPECT_EQ(r.read_double_attr("/m/d", "scale"), 3.0);
    EXPECT_EQ(r.read_string_attr("/ints", "unit"), "count");
    EXPECT_EQ(r.read_int_attr("/new/group", "id"), 5);
    EXPECT_EQ(r.read_int_attr("/", "complete"), 1);

    EXPECT_TRUE(r.has("/"));
    EXPECT_TRUE(r.has("/a/b"));
    EXPECT_TRUE(r.has("a/b/c/big"));
    EXPECT_FALSE(r.has("/a/x/c"));
    EXPECT_FALSE(r.has("/d/inside_a_dataset"));
    EXPECT_TRUE(r.has_attr("/m/d", "scale"));
    EXPECT_FALSE(r.has_attr("/m/d", "other"));
    EXPECT_FALSE(r.has_attr("/nothing", "scale"));
  }
  EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL), 0) << "an HDF5 handle was left open";
}

// The byte shuffle before deflate: the values read back exactly, and a slowly varying double series (impact times
// and impulses are such) takes less room than deflated alone.
TEST_F(H5File, ShuffledChunksRoundTripAndCompressBetter) {
  std::vector<double> series(60000);
  for (std::size_t i = 0; i < series.size(); ++i)
    series[i] = 1.0 + static_cast<double>(i) * 1e-3 + 0.1 * std::sin(static_cast<double>(i) * 0.37);
  auto write = [&](const std::string& path, bool shuffle) {
    H5Writer w(path);
    w.write_vector("/s", series, {.chunk = 1 << 14, .deflate = 1, .shuffle = shuffle});
    w.commit();
    return fs::file_size(path);
  };
  const auto shuffled = write(file("shuffled.h5"), true), plain = write(file("plain.h5"), false);
  EXPECT_EQ(H5Reader(file("shuffled.h5")).read_vector<double>("/s"), series);
  EXPECT_EQ(H5Reader(file("plain.h5")).read_vector<double>("/s"), series);
  EXPECT_LT(shuffled, plain);
}

TEST_F(H5File, ReadsWideningConversionsOnly) {
  const std::string path = file("conv.h5");
  {
    H5Writer w(path);
    w.write_vector("/f", std::vector<float>{1.25f});
    w.write_vector("/i", std::vector<std::int32_t>{-3});
    w.write_vector("/d", std::vector<double>{0.1});
    w.set_int_attr("/", "n", 1);
    w.commit();
  }
  const H5Reader r(path);
  EXPECT_EQ(r.read_vector<double>("/f"), std::vector<double>{1.25});
  EXPECT_EQ(r.read_vector<std::int64_t>("/i"), std::vector<std::int64_t>{-3});
  EXPECT_NE(io_error([&] { r.read_vector<float>("/d"); }).find("float64"), std::string::npos);
  EXPECT_NE(io_error([&] { r.read_vector<std::int64_t>("/d"); }).find("/d"), std::string::npos);
  EXPECT_NE(io_error([&] { r.read_vector<double>("/i"); }).find("int32"), std::string::npos);
  EXPECT_NE(io_error([&] { r.read_double_attr("/", "n"); }).find("'n'"), std::string::npos);
}

TEST_F(H5File, ReadsFixedLengthStrings) {
  const std::string path = file("fixed.h5");
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, 8);
  H5Tset_strpad(t, H5T_STR_NULLPAD);
  const hid_t s = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(f, "name", t, s, H5P_DEFAULT, H5P_DEFAULT);
  const char buf[8] = {'a', 'b', 'c', 0, 0, 0, 0, 0};
  H5Awrite(a, t, buf);
  H5Aclose(a);
  H5Sclose(s);
  H5Tclose(t);
  H5Fclose(f);
  EXPECT_EQ(H5Reader(path).read_string_attr("/", "name"), "abc");
}

TEST_F(H5File, PartialFileRemovedWithoutCommit) {
  const std::string path = file("out.h5");
  {
    H5Writer w(path);
    EXPECT_EQ(w.partial_path(), path + ".partial-" + std::to_string(getpid()));
    w.write_vector("/x", std::vector<double>{1, 2});
    EXPECT_TRUE(fs::exists(w.partial_path()));
    EXPECT_FALSE(fs::exists(path));
  }
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(H5File, PartialFileRemovedWhenWritingThrows) {
  const std::string path = file("out.h5");
  EXPECT_THROW(
      {
        H5Writer w(path);
        w.write_matrix("/m", std::vector<double>{1, 2, 3}, 2, 2);
      },
      IoError);
  EXPECT_TRUE(fs::is_empty(dir_));
  EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL), 0) << "an HDF5 handle was left open";
}

TEST_F(H5File, CommitIncompleteMarksFileIncomplete) {
  const std::string path = file("out.h5");
  {
    H5Writer w(path);
    w.write_vector("/x", std::vector<double>{1});
    w.commit_incomplete();
    EXPECT_FALSE(fs::exists(w.partial_path()));
  }
  const H5Reader r(path);
  EXPECT_EQ(r.read_int_attr("/", "complete"), 0);
  EXPECT_EQ(r.read_vector<double>("/x"), std::vector<double>{1});
}

TEST_F(H5File, CommitReplacesAnExistingFileAndEndsWriting) {
  const std::string path = file("out.h5");
  { std::ofstream(path) << "old"; }
  H5Writer w(path);
  w.set_int_attr("/", "v", 2);
  w.commit();
  EXPECT_EQ(H5Reader(path).read_int_attr("/", "v"), 2);
  EXPECT_NE(io_error([&] { w.set_int_attr("/", "v", 3); }).find(path), std::string::npos);
}

TEST_F(H5File, CheckWritableRejectsMissingDirectory) {
  const std::string path = file("no/such/dir/out.h5");
  const std::string msg = io_error([&] { check_writable(path); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;
  EXPECT_NE(io_error([&] { H5Writer w(path); }).find(path), std::string::npos);
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(H5File, CheckWritableRejectsDirectory) {
  const std::string msg = io_error([&] { check_writable(dir_.string()); });
  EXPECT_NE(msg.find(dir_.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("directory"), std::string::npos) << msg;
  EXPECT_NE(io_error([&] { check_writable(""); }).find("empty"), std::string::npos);
  EXPECT_NO_THROW(check_writable(file("new.h5")));
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(H5File, CheckWritableRejectsReadOnlyDirectory) {
  if (geteuid() == 0) GTEST_SKIP() << "root may write to any directory";
  fs::permissions(dir_, fs::perms::owner_read | fs::perms::owner_exec);
  const std::string msg = io_error([&] { check_writable(file("out.h5")); });
  fs::permissions(dir_, fs::perms::owner_all);
  EXPECT_NE(msg.find("not writable"), std::string::npos) << msg;
}

TEST_F(H5File, ReadErrorsNameTheFileAndObject) {
  const std::string path = file("r.h5");
  {
    H5Writer w(path);
    w.write_vector("/g/v", std::vector<double>{1, 2, 3});
    w.set_double_attr("/g", "a", 1);
    w.commit();
  }
  std::string missing, shape, rank, matrix_shape, group, attr, attr_obj, attr_type;
  {
    const H5Reader r(path);
    ::testing::internal::CaptureStderr();
    missing = io_error([&] { r.read_vector<double>("/g/nope"); });
    shape = io_error([&] { r.read_vector<double>("/g/v", 4); });
    rank = io_error([&] { r.read_matrix<double>("/g/v"); });
    matrix_shape = io_error([&] { r.read_matrix<double>("/g/v", 3, 1); });
    group = io_error([&] { r.read_vector<double>("/g"); });
    attr = io_error([&] { r.read_double_attr("/g", "b"); });
    attr_obj = io_error([&] { r.read_double_attr("/h", "a"); });
    attr_type = io_error([&] { r.read_string_attr("/g", "a"); });
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << "HDF5 printed its error stack";
  }
  EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL), 0) << "an HDF5 handle was left open";

  for (const std::string& msg : {missing, shape, rank, matrix_shape, group, attr, attr_obj, attr_type})
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(missing.find("/g/nope"), std::string::npos) << missing;
  EXPECT_NE(shape.find("/g/v"), std::string::npos) << shape;
  EXPECT_NE(shape.find("[3]"), std::string::npos) << shape;
  EXPECT_NE(shape.find("[4]"), std::string::npos) << shape;
  EXPECT_NE(rank.find("rank 1"), std::string::npos) << rank;
  EXPECT_NE(matrix_shape.find("rank"), std::string::npos) << matrix_shape;
  EXPECT_NE(group.find("not a dataset"), std::string::npos) << group;
  EXPECT_NE(attr.find("'b'"), std::string::npos) << attr;
  EXPECT_NE(attr_obj.find("/h"), std::string::npos) << attr_obj;
  EXPECT_NE(attr_type.find("string"), std::string::npos) << attr_type;
}

TEST_F(H5File, OpenErrorsNameTheFile) {
  const std::string missing = file("missing.h5");
  EXPECT_NE(io_error([&] { H5Reader r(missing); }).find(missing), std::string::npos);
  const std::string text = file("text.h5");
  std::ofstream(text) << "not an HDF5 file\n";
  ::testing::internal::CaptureStderr();
  const std::string msg = io_error([&] { H5Reader r(text); });
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_NE(msg.find(text), std::string::npos) << msg;
}

// ---------------------------------------------------------------------------------------------- modal file

// A small hand-made modal model of N = 3 modes, consistent with the schema's checks.
ModalModel hand_model() {
  ModalModel m;
  m.modes = 3;
  m.state[0] = {{100, 350, 870}, {0.1, -0.02, 0.03}, {1.5, 0.2, -0.7}, {1.5, 0.1, -0.7}, {0, 20, 1e-3}};
  m.state[1] = {{210, 360, 900}, {0.09, 0.01, -0.02}, {0.3, -0.4, 0.5}, {0.3, -0.5, 0.5}, {0, 10, 2e-3}};
  m.T01.resize(3, 3);
  m.T01 << 0.9, 0.1, 0.0, -0.1, 0.95, 0.05, 0.01, -0.04, 0.99;
  m.k = 1.33e6;
  m.c = 1e-4;
  m.omega1 = 100;
  m.k_b = 3.77e5;
  m.L = 0.3;
  return m;
}

// Writes m as another code would, following docs/modal-schema.md (no params_toml); omits the root attribute
// or object named skip.
void write_foreign(const std::string& path, const ModalModel& m, const std::string& skip = "", std::size_t g = 5) {
  H5Writer w(path);
  const auto attr = [&](const std::string& name, double v) {
    if (name != skip) w.set_double_attr("/", name, v);
  };
  const auto vec = [&](const std::string& name, const std::vector<double>& v) {
    if (name != skip) w.write_vector(name, v);
  };
  if (skip != "schema") w.set_string_attr("/", "schema", kModalSchema);
  if (skip != "modes") w.set_int_attr("/", "modes", m.modes);
  attr("omega1_rad_s", m.omega1);
  attr("k_b", m.k_b);
  attr("L", m.L);
  attr("contact_k", m.k);
  attr("contact_c", m.c);
  attr("contact_d", 0.0);
  std::vector<double> x(g);
  for (std::size_t i = 0; i < g; ++i) x[i] = m.L * static_cast<double>(i) / static_cast<double>(g - 1);
  vec("/x", x);
  for (int s = 0; s < 2; ++s) {
    const std::string grp = "/state" + std::to_string(s);
    const StateModal& st = m.state[s];
    std::vector<double> star;
    for (const double w : st.omega) star.push_back(w / m.omega1);
    vec(grp + "/omega_rad_s", st.omega);
    vec(grp + "/omega_star", star);
    vec(grp + "/gamma", st.gamma);
    vec(grp + "/psi", st.psi);
    vec(grp + "/Y", st.Y);
    vec(grp + "/Theta", st.Theta);
    if (grp + "/shapes" != skip)
      w.write_matrix(grp + "/shapes", std::vector<double>(st.omega.size() * g, 0.5), st.omega.size(), g);
  }
  if (skip != "/T01") {
    std::vector<double> t;
    for (Eigen::Index p = 0; p < m.T01.rows(); ++p)
      for (Eigen::Index q = 0; q < m.T01.cols(); ++q) t.push_back(m.T01(p, q));
    w.write_matrix("/T01", t, m.T01.rows(), m.T01.cols());
  }
  w.commit();
}

// Exact equality of two modal models.
void expect_same(const ModalModel& a, const ModalModel& b) {
  EXPECT_EQ(a.modes, b.modes);
  for (int s = 0; s < 2; ++s) {
    EXPECT_EQ(a.state[s].omega, b.state[s].omega) << "state " << s;
    EXPECT_EQ(a.state[s].gamma, b.state[s].gamma) << "state " << s;
    EXPECT_EQ(a.state[s].psi, b.state[s].psi) << "state " << s;
    EXPECT_EQ(a.state[s].Y, b.state[s].Y) << "state " << s;
    EXPECT_EQ(a.state[s].Theta, b.state[s].Theta) << "state " << s;
  }
  ASSERT_EQ(a.T01.rows(), b.T01.rows());
  ASSERT_EQ(a.T01.cols(), b.T01.cols());
  EXPECT_TRUE((a.T01.array() == b.T01.array()).all());
  EXPECT_EQ(a.k, b.k);
  EXPECT_EQ(a.c, b.c);
  EXPECT_EQ(a.omega1, b.omega1);
  EXPECT_EQ(a.k_b, b.k_b);
  EXPECT_EQ(a.L, b.L);
}

// The message of the IoError that reading m (after writing it with skip omitted) throws.
std::string modal_error(const std::string& path, const ModalModel& m, const std::string& skip = "") {
  write_foreign(path, m, skip);
  return io_error([&] { read_modal_h5(path); });
}

TEST_F(H5Modal, ReadsAForeignFile) {
  const std::string path = file("foreign.h5");
  const ModalModel m = hand_model();
  write_foreign(path, m);
  expect_same(read_modal_h5(path), m);
}

TEST_F(H5Modal, RejectsAMissingObject) {
  const std::string path = file("m.h5");
  for (const std::string name : {"schema", "modes", "omega1_rad_s", "k_b", "L", "contact_k", "contact_c", "contact_d",
                                 "/x", "/T01", "/state0/omega_rad_s", "/state0/omega_star", "/state1/gamma",
                                 "/state1/psi", "/state0/Y", "/state1/Theta", "/state1/shapes"}) {
    const std::string msg = modal_error(path, hand_model(), name);
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(name.starts_with('/') ? name : "'" + name + "'"), std::string::npos) << msg;
  }
}

TEST_F(H5Modal, RejectsFilesOverTheLimits) {
  const std::string path = file("m.h5");
  write_foreign(path, hand_model(), "", 100001); // the grid's limit is 1e5 points
  std::string msg = io_error([&] { read_modal_h5(path); });
  EXPECT_NE(msg.find("/x: has 100001 points, more than the limit of 100000"), std::string::npos) << msg;
  write_foreign(path, hand_model(), "", 100000);
  EXPECT_EQ(read_modal_h5(path).modes, 3);

  const std::string big = file("big.h5"); // 64 MiB + 1 byte (sparse): refused before HDF5 reads it
  std::ofstream{big}.close();
  std::filesystem::resize_file(big, (std::uintmax_t{64} << 20) + 1);
  msg = io_error([&] { read_modal_h5(big); });
  EXPECT_NE(msg.find(big + ": 67108865 bytes, more than the limit of 64 MiB"), std::string::npos) << msg;
}

TEST_F(H5Modal, RejectsInconsistentSizes) {
  const std::string path = file("m.h5");
  ModalModel m = hand_model();
  m.state[1].psi.pop_back();
  std::string msg = modal_error(path, m);
  EXPECT_NE(msg.find("/state1/psi"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[2]"), std::string::npos) << msg;

  m = hand_model();
  m.T01.conservativeResize(3, 2);
  msg = modal_error(path, m);
  EXPECT_NE(msg.find("/T01"), std::string::npos) << msg;

  m = hand_model();
  m.modes = 4;
  msg = modal_error(path, m);
  EXPECT_NE(msg.find("/state0/omega_rad_s"), std::string::npos) << msg;
}

TEST_F(H5Modal, RejectsBadFrequencies) {
  const std::string path = file("m.h5");
  ModalModel m = hand_model();
  std::swap(m.state[1].omega[1], m.state[1].omega[2]);
  std::string msg = modal_error(path, m);
  EXPECT_NE(msg.find("/state1/omega_rad_s"), std::string::npos) << msg;
  EXPECT_NE(msg.find("ascending"), std::string::npos) << msg;

  m = hand_model();
  m.state[1].omega[0] = 0;
  msg = modal_error(path, m);
  EXPECT_NE(msg.find("/state1/omega_rad_s"), std::string::npos) << msg;
  EXPECT_NE(msg.find("> 0"), std::string::npos) << msg;

  m = hand_model();
  m.omega1 = 101;
  msg = modal_error(path, m);
  EXPECT_NE(msg.find("omega1_rad_s"), std::string::npos) << msg;
}

TEST_F(H5Modal, RejectsNonFiniteValues) {
  const std::string path = file("m.h5");
  ModalModel m = hand_model();
  m.state[0].gamma[1] = std::nan("");
  std::string msg = modal_error(path, m);
  EXPECT_NE(msg.find("/state0/gamma"), std::string::npos) << msg;

  m = hand_model();
  m.T01(2, 1) = std::numeric_limits<double>::infinity();
  msg = modal_error(path, m);
  EXPECT_NE(msg.find("/T01"), std::string::npos) << msg;

  m = hand_model();
  m.c = std::nan("");
  msg = modal_error(path, m);
  EXPECT_NE(msg.find("contact_c"), std::string::npos) << msg;
}

TEST_F(H5Modal, RejectsAnotherSchema) {
  const std::string path = file("m.h5");
  {
    H5Writer w(path);
    w.set_string_attr("/", "schema", "something-else");
    w.commit();
  }
  const std::string msg = io_error([&] { read_modal_h5(path); });
  EXPECT_NE(msg.find("something-else"), std::string::npos) << msg;
}

TEST_F(H5Modal, PaperSetRoundTripsExactly) {
  const std::string path = file("paper.h5");
  const ModeSet ms = solve_modes(paper2007());
  const std::string toml = to_toml(ms.params);
  const int grid = 301;
  write_modal_h5(path, ms, grid, toml);
  expect_same(read_modal_h5(path), ms.modal());

  const H5Reader r(path);
  EXPECT_EQ(r.read_string_attr("/", "schema"), kModalSchema);
  EXPECT_EQ(r.read_string_attr("/", "params_toml"), toml);
  EXPECT_EQ(r.read_string_attr("/", "program_version"), VIBROSWEEP_VERSION);
  EXPECT_EQ(r.read_int_attr("/", "complete"), 1);
  EXPECT_EQ(r.read_double_attr("/", "contact_d"), ms.params.contact_offset());
  const std::vector<double> x = r.read_vector<double>("/x", grid);
  EXPECT_EQ(x.front(), 0.0);
  EXPECT_EQ(x.back(), ms.params.total_length());
  const std::size_t n = static_cast<std::size_t>(ms.params.modes);
  for (int s = 0; s < 2; ++s) {
    const std::string grp = "/state" + std::to_string(s);
    const Array2<double> shapes = r.read_matrix<double>(grp + "/shapes", n, grid);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < x.size(); j += 50)
        EXPECT_EQ(shapes(i, j), ms.displacement(s, static_cast<int>(i), x[j]));
    const std::vector<double> star = r.read_vector<double>(grp + "/omega_star", n);
    EXPECT_DOUBLE_EQ(star[0] * ms.omega1, ms.state[s].omega[0]);
  }
}

} // namespace
} // namespace vs
