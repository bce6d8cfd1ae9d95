// Runs a program (by default the vibrosweep executable) as a child process and captures what it did:
// exit status, stdout and stderr separately. Shared by every CLI test.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace vs::test {

/// Path of the vibrosweep executable under test (the VIBROSWEEP_CLI macro of the tests target).
std::string cli_path();

/// How to run the child.
struct RunOptions {
  std::string executable;                               ///< program to run; empty: cli_path()
  std::string cwd;                                      ///< working directory of the child; empty: the test's own
  std::string stdin_text;                               ///< fed to the child's stdin (an empty string: stdin is empty)
  std::vector<std::pair<std::string, std::string>> env; ///< variables set (or replaced) in the inherited environment
  double timeout_s = 300; ///< the child is killed (SIGKILL) after this long; <= 0: no limit
};

/// What one run did.
struct RunResult {
  std::string command;    ///< the command line, for messages
  int exit_code = -1;     ///< the exit status; 128 + signal number if a signal ended the child
  bool signaled = false;  ///< a signal ended the child (a timeout kill included)
  bool timed_out = false; ///< killed after RunOptions::timeout_s
  double wall_s = 0;      ///< wall-clock seconds from start to reaping
  std::string out, err;   ///< everything the child wrote to stdout and to stderr

  /// True if the child exited normally with status 0.
  bool ok() const { return !signaled && exit_code == 0; }
};

/// Runs `executable args...` (no shell; args are passed as they are) and waits for it.
/// Throws std::runtime_error if the child cannot be started (e.g. the executable is missing).
RunResult run_program(const std::vector<std::string>& args, const RunOptions& options = {});

/// Runs the vibrosweep executable with args: run_program with the default executable.
RunResult run_cli(const std::vector<std::string>& args, const RunOptions& options = {});

/// Command line, exit status and both streams (each cut to its last 4000 characters): for failure messages.
std::ostream& operator<<(std::ostream& os, const RunResult& r);

/// A fresh, empty directory under the system temp directory, removed with everything in it on destruction.
class ScratchDir {
public:
  explicit ScratchDir(const std::string& prefix = "vs-cli");
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return dir_; }
  /// Path of an entry of the directory, as a string (not created).
  std::string file(const std::string& name) const;
  /// Names of every entry below the directory (recursive, relative paths, sorted).
  std::vector<std::string> entries() const;

private:
  std::filesystem::path dir_;
};

} // namespace vs::test
