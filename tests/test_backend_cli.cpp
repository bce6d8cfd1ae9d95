// --backend on the sweep command: cpu is the default and is recorded; cuda without a usable device (or without CUDA
// support in the build) exits 2 with the reason and writes nothing.
#include "io/h5file.hpp"
#include "kernels/cuda_backend.hpp"
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace vs::test {
namespace {

TEST(CliBackend, CudaWithoutDeviceExitsTwoAndWritesNothing) {
  if (cuda_unavailable().empty()) GTEST_SKIP() << "a CUDA device is present: tests/gpu covers the GPU path";
  ScratchDir dir;
  const std::string out = dir.file("s.h5");
  const RunResult r = run_cli({"sweep", "--preset", "paper2007", "--omega-list", "1.36,2.04", "--transient", "2",
                               "--record", "2", "--backend", "cuda", "--out", out, "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << r;
  if (cuda_built())
    EXPECT_NE(r.err.find("vibrosweep: --backend cuda: "), std::string::npos) << r;
  else
    EXPECT_NE(r.err.find("vibrosweep: --backend cuda: this build has no CUDA support (reconfigure with "
                         "-DVIBROSWEEP_CUDA=ON)"),
              std::string::npos)
        << r;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliBackend, UnknownBackendIsAUsageError) {
  ScratchDir dir;
  const RunResult r = run_cli({"sweep", "--preset", "paper2007", "--omega-list", "1.36", "--backend", "opencl", "--out",
                               dir.file("s.h5"), "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << r;
  EXPECT_NE(r.err.find("--backend = opencl: must be cpu or cuda"), std::string::npos) << r;
}

TEST(CliBackend, CpuIsTheDefaultAndIsRecorded) {
  ScratchDir dir;
  const std::string out = dir.file("s.h5");
  const RunResult r = run_cli({"sweep", "--preset", "paper2007", "--omega-list", "1.36", "--transient", "2", "--record",
                               "2", "--out", out, "--quiet"});
  ASSERT_TRUE(r.ok()) << r;
  H5Reader h(out);
  EXPECT_EQ(h.read_string_attr("/", "backend"), "cpu");
}

} // namespace
} // namespace vs::test
