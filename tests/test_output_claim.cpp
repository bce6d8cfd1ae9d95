// OutputClaim and stale partial files: a run's claim on its --out, a second live run refused, the partial files of
// killed runs deleted; through the library and through trace and modes.
#include "io/output_claim.hpp"

#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

namespace vs {
namespace {

namespace fs = std::filesystem;

using test::io_error;
using test::run_cli;
using test::TempDir;

using OutputClaims = TempDir;

// A child process that waits until killed: a live pid other than ours.
class LiveChild {
public:
  LiveChild() : pid_(fork()) {
    if (pid_ == 0) {
      pause();
      _exit(0);
    }
  }
  ~LiveChild() {
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  pid_t pid() const { return pid_; }

private:
  pid_t pid_;
};

// The pid of a process that has ended (as a SIGKILLed run's).
pid_t dead_pid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  waitpid(pid, nullptr, 0);
  return pid;
}

// Creates an empty "<out>.partial-<pid>" as a writer of that pid would have.
std::string partial_of(const std::string& out, pid_t pid) {
  const std::string p = out + ".partial-" + std::to_string(pid);
  std::ofstream{p};
  return p;
}

TEST_F(OutputClaims, HoldsThePartialFileWhileItLives) {
  const std::string out = file("o.h5");
  {
    const OutputClaim claim(out);
    EXPECT_TRUE(fs::exists(out + ".partial-" + std::to_string(getpid())));
  }
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(OutputClaims, RefusesWhileAnotherLiveProcessWrites) {
  const std::string out = file("o.h5");
  const LiveChild other;
  const std::string theirs = partial_of(out, other.pid());
  const std::string msg = io_error([&] { OutputClaim claim(out); });
  EXPECT_NE(msg.find("another run (pid " + std::to_string(other.pid()) + ")"), std::string::npos) << msg;
  EXPECT_TRUE(fs::exists(theirs));
  EXPECT_FALSE(fs::exists(out + ".partial-" + std::to_string(getpid()))) << "a refused claim left its file";
}

TEST_F(OutputClaims, DeletesThePartialFilesOfEndedProcesses) {
  const std::string out = file("o.h5");
  const std::string stale = partial_of(out, dead_pid());
  const std::string other = partial_of(file("other.h5"), dead_pid()); // another output's: not ours to delete
  {
    const OutputClaim claim(out);
    EXPECT_FALSE(fs::exists(stale));
  }
  EXPECT_TRUE(fs::exists(other));
}

TEST_F(OutputClaims, TraceAndModesRefuseALiveWriterAndDeleteStalePartials) {
  const std::vector<std::vector<std::string>> commands = {
      {"trace", "--omega", "1.5", "--transient", "2", "--record", "2", "--out"}, {"modes", "--modes", "2", "--out"}};
  for (std::vector<std::string> args : commands) {
    const std::string out = file(args[0] + ".h5");
    args.push_back(out);
    {
      const LiveChild other;
      partial_of(out, other.pid());
      const auto r = run_cli(args);
      EXPECT_EQ(r.exit_code, 2) << r.command << "\n" << r.err;
      EXPECT_NE(r.err.find("another run"), std::string::npos) << r.err;
      EXPECT_FALSE(fs::exists(out)) << r.command;
    }
    fs::remove_all(dir_);
    fs::create_directory(dir_);
    const std::string stale = partial_of(out, dead_pid()); // a run killed (SIGKILL) while it wrote
    const auto r = run_cli(args);
    EXPECT_TRUE(r.ok()) << r.command << "\n" << r.err;
    EXPECT_TRUE(fs::exists(out));
    EXPECT_FALSE(fs::exists(stale)) << r.command << " left the stale partial file";
    EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}), 1) << r.command;
    fs::remove(out);
  }
}

} // namespace
} // namespace vs
