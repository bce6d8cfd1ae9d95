#include "support/cli_runner.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fcntl.h>
#include <signal.h>
#include <stdexcept>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

namespace vs::test {

namespace fs = std::filesystem;

namespace {

// An anonymous temp file: created with mkostemp, unlinked at once, closed on destruction.
class TempFile {
public:
  TempFile() {
    std::string tmpl = (fs::temp_directory_path() / "vs-run-XXXXXX").string();
    fd_ = mkostemp(tmpl.data(), O_CLOEXEC);
    if (fd_ < 0)
      throw std::runtime_error("run_program: cannot create a temp file: " + std::string(std::strerror(errno)));
    unlink(tmpl.c_str());
  }
  ~TempFile() { close(fd_); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;

  int fd() const { return fd_; }

  void write_all(const std::string& text) const {
    for (size_t done = 0; done < text.size();) {
      const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw std::runtime_error("run_program: cannot write a temp file");
      done += static_cast<size_t>(n);
    }
    lseek(fd_, 0, SEEK_SET);
  }

  std::string read_all() const {
    std::string text;
    lseek(fd_, 0, SEEK_SET);
    char buf[65536];
    for (;;) {
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      text.append(buf, static_cast<size_t>(n));
    }
    return text;
  }

private:
  int fd_ = -1;
};

// The inherited environment with the given variables set or replaced, as "NAME=value" strings.
std::vector<std::string> environment(const std::vector<std::pair<std::string, std::string>>& overrides) {
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e) {
    const std::string entry = *e;
    const std::string name = entry.substr(0, entry.find('='));
    const bool replaced =
        std::any_of(overrides.begin(), overrides.end(), [&](const auto& kv) { return kv.first == name; });
    if (!replaced) env.push_back(entry);
  }
  for (const auto& [name, value] : overrides) env.push_back(name + "=" + value);
  return env;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> p;
  for (std::string& s : strings) p.push_back(s.data());
  p.push_back(nullptr);
  return p;
}

// Shell-like quoting of one argument, for the printed command line only.
std::string quoted(const std::string& arg) {
  if (!arg.empty() && arg.find_first_of(" \t\n'\"\\$`*?[]{}();&|<>!#~") == std::string::npos) return arg;
  std::string q = "'";
  for (char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The last n characters of s, marked when cut.
std::string tail(const std::string& s, size_t n) {
  return s.size() <= n ? s : "[... " + std::to_string(s.size() - n) + " characters cut]" + s.substr(s.size() - n);
}

} // namespace

std::string cli_path() {
  return VIBROSWEEP_CLI;
}

RunResult run_program(const std::vector<std::string>& args, const RunOptions& options) {
  const std::string exe = options.executable.empty() ? cli_path() : options.executable;
  std::vector<std::string> argv_s{exe};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<std::string> env_s = environment(options.env);
  const std::vector<char*> argv = pointers(argv_s), envp = pointers(env_s);

  RunResult r;
  for (const std::string& a : argv_s) {
    if (!r.command.empty()) r.command += ' ';
    r.command += quoted(a);
  }

  const TempFile in, out, err;
  in.write_all(options.stdin_text);
  int report[2]; // exec failure: the child writes its errno here; closed on a successful exec
  if (pipe2(report, O_CLOEXEC) != 0)
    throw std::runtime_error("run_program: pipe2 failed: " + std::string(std::strerror(errno)));
  const char* cwd = options.cwd.empty() ? nullptr : options.cwd.c_str();

  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) {
    close(report[0]);
    close(report[1]);
    throw std::runtime_error("run_program: fork failed: " + std::string(std::strerror(errno)));
  }
  if (pid == 0) {
    // Child: only async-signal-safe calls from here on.
    int e = 0;
    if (dup2(in.fd(), 0) < 0 || dup2(out.fd(), 1) < 0 || dup2(err.fd(), 2) < 0)
      e = errno;
    else if (cwd && chdir(cwd) != 0)
      e = errno;
    else {
      execve(argv[0], argv.data(), envp.data());
      e = errno;
    }
    [[maybe_unused]] const ssize_t n = ::write(report[1], &e, sizeof e);
    _exit(127);
  }
  close(report[1]);
  int child_errno = 0;
  ssize_t got;
  do got = ::read(report[0], &child_errno, sizeof child_errno);
  while (got < 0 && errno == EINTR);
  close(report[0]);

  int status = 0;
  auto delay = std::chrono::microseconds(200);
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (w < 0 && errno != EINTR)
      throw std::runtime_error("run_program: waitpid failed: " + std::string(std::strerror(errno)));
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (options.timeout_s > 0 && elapsed > options.timeout_s && !r.timed_out) {
      kill(pid, SIGKILL);
      r.timed_out = true;
    }
    std::this_thread::sleep_for(delay);
    delay = std::min(delay * 2, std::chrono::microseconds(20000));
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (got == static_cast<ssize_t>(sizeof child_errno))
    throw std::runtime_error("run_program: cannot start '" + exe + "'" +
                             (cwd ? " in '" + options.cwd + "'" : std::string()) + ": " + std::strerror(child_errno));
  if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    r.signaled = true;
    r.exit_code = 128 + WTERMSIG(status);
  }
  r.out = out.read_all();
  r.err = err.read_all();
  return r;
}

RunResult run_cli(const std::vector<std::string>& args, const RunOptions& options) {
  RunOptions o = options;
  if (o.executable.empty()) o.executable = cli_path();
  return run_program(args, o);
}

std::ostream& operator<<(std::ostream& os, const RunResult& r) {
  os << "command: " << r.command << "\nexit code: " << r.exit_code;
  if (r.timed_out)
    os << " (killed after the timeout)";
  else if (r.signaled)
    os << " (signal " << r.exit_code - 128 << ")";
  return os << "\n--- stdout ---\n" << tail(r.out, 4000) << "\n--- stderr ---\n" << tail(r.err, 4000) << "\n---";
}

ScratchDir::ScratchDir(const std::string& prefix) {
  std::string tmpl = (fs::temp_directory_path() / (prefix + "-XXXXXX")).string();
  if (!mkdtemp(tmpl.data()))
    throw std::runtime_error("ScratchDir: mkdtemp failed: " + std::string(std::strerror(errno)));
  dir_ = tmpl;
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

std::string ScratchDir::file(const std::string& name) const {
  return (dir_ / name).string();
}

std::vector<std::string> ScratchDir::entries() const {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir_)) names.push_back(fs::relative(e.path(), dir_).string());
  std::sort(names.begin(), names.end());
  return names;
}

} // namespace vs::test
