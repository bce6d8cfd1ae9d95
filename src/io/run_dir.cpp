#include "io/run_dir.hpp"

#include "io/h5file.hpp"
#include "io/output_claim.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <sys/file.h>
#include <unistd.h>

namespace vs {

namespace fs = std::filesystem;

namespace {

// The line of `text` that holds character i.
std::string line_at(const std::string& text, size_t i) {
  const size_t a = i == 0 ? std::string::npos : text.rfind('\n', i - 1);
  const size_t start = a == std::string::npos ? 0 : a + 1;
  return text.substr(start, text.find('\n', start) - start);
}

} // namespace

std::string parts_dir_of(const std::string& out) {
  return out + ".parts";
}

RunDir::RunDir(const std::string& out, const std::string& identity, const std::string& job_schema, bool resume)
    : dir_(parts_dir_of(out)) {
  std::error_code ec;
  const bool exists = fs::exists(dir_, ec);
  if (exists && !fs::is_directory(dir_, ec)) throw IoError(dir_ + ": exists and is not a directory");
  if (!resume && exists)
    throw IoError(dir_ + ": holds an interrupted run of " + out + "; continue it with --resume, or delete " + dir_);
  if (resume && !exists)
    throw IoError("--resume: nothing to resume for " + out + " (no " + dir_ +
                  (fs::exists(out, ec) ? "; " + out + " is all that is left: run it again without --resume)" : ")"));
  if (!exists) {
    check_writable(dir_);
    if (!fs::create_directory(dir_, ec)) throw IoError(dir_ + ": cannot create (" + ec.message() + ")");
  }
  lock_fd_ = ::open((dir_ + "/lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw IoError(dir_ + "/lock: cannot open (" + std::strerror(errno) + ")");
  if (flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw IoError(dir_ + ": another run is writing " + out + " now");
  }
  if (resume) {
    if (!fs::exists(job_file(), ec)) throw IoError("--resume: " + dir_ + " has no job file: not a vibrosweep run");
    const H5Reader f(job_file());
    if (!f.has_attr("/", "schema") || f.read_string_attr("/", "schema") != job_schema)
      throw IoError("--resume: " + job_file() + " is not a " + job_schema + " file of this version of vibrosweep");
    const std::string was = f.read_string_attr("/", "identity");
    if (was != identity) {
      size_t i = 0;
      while (i < was.size() && i < identity.size() && was[i] == identity[i]) ++i;
      throw IoError("--resume: this command differs from the run in " + dir_ + ": it recorded '" + line_at(was, i) +
                    "', this command gives '" + line_at(identity, i) + "'");
    }
  }
  remove_stale_partials(out);
}

RunDir::~RunDir() {
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

std::vector<std::string> RunDir::finished_files() const {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_, ec)) {
    const std::string name = e.path().filename().string();
    if (name.find(".partial-") != std::string::npos) // a part a killed process did not finish
      fs::remove(e.path(), ec);
    else
      names.push_back(name);
  }
  return names;
}

void RunDir::remove() {
  if (lock_fd_ >= 0) ::close(lock_fd_);
  lock_fd_ = -1;
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

} // namespace vs
