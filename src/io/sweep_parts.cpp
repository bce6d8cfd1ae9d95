#include "io/sweep_parts.hpp"

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <sys/file.h>
#include <unistd.h>

namespace vs {

namespace fs = std::filesystem;

namespace {

constexpr const char* kJobFile = "job.h5";

// Parses "cols-<first>-<last>.h5"; false for any other name.
bool parse_part_name(const std::string& name, ColumnRange& c) {
  long long a = 0, b = 0;
  int used = 0;
  if (std::sscanf(name.c_str(), "cols-%lld-%lld.h5%n", &a, &b, &used) != 2 || used != static_cast<int>(name.size()))
    return false;
  c = {a, b};
  return a >= 0 && b > a;
}

} // namespace

std::string parts_dir_of(const std::string& out) {
  return out + ".parts";
}

SweepPartsDir::SweepPartsDir(const std::string& out, const SweepJob& job, const SweepRunInfo& info, bool resume)
    : dir_(parts_dir_of(out)), identity_(info.identity), job_(job) {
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
  const std::string job_file = dir_ + "/" + kJobFile;
  if (resume) {
    if (!fs::exists(job_file, ec)) throw IoError("--resume: " + dir_ + " has no job file: not a vibrosweep run");
    const H5Reader f(job_file);
    if (!f.has_attr("/", "schema") || f.read_string_attr("/", "schema") != "vibrosweep-sweep-job-1")
      throw IoError("--resume: " + job_file + " was not written by this version of vibrosweep");
    const std::string was = f.read_string_attr("/", "identity");
    if (was != identity_) {
      // Name the first differing line.
      size_t i = 0;
      while (i < was.size() && i < identity_.size() && was[i] == identity_[i]) ++i;
      const size_t a = was.rfind('\n', i == 0 ? 0 : i - 1);
      const size_t start = a == std::string::npos ? 0 : a + 1;
      const std::string old_line = was.substr(start, was.find('\n', start) - start);
      const std::string new_line = identity_.substr(start, identity_.find('\n', start) - start);
      throw IoError("--resume: this command differs from the run in " + dir_ + ": it recorded '" + old_line +
                    "', this command gives '" + new_line + "'");
    }
    if (f.read_int_attr("/", "slice_first") != job.slice.first || f.read_int_attr("/", "slice_last") != job.slice.last)
      throw IoError("--resume: the run in " + dir_ + " computes other --lanes");
  }
  scan();
  if (!resume) write_sweep_info(job_file, job, info);
  // The output's partial files left by a run killed while merging (their process is gone).
  const fs::path out_path(out);
  const fs::path out_dir = out_path.parent_path().empty() ? fs::path(".") : out_path.parent_path();
  const std::string stem = out_path.filename().string() + ".partial-";
  for (const auto& e : fs::directory_iterator(out_dir, ec)) {
    const std::string name = e.path().filename().string();
    if (!name.starts_with(stem)) continue;
    const long pid = std::strtol(name.c_str() + stem.size(), nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) fs::remove(e.path(), ec);
  }
}

SweepPartsDir::~SweepPartsDir() {
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

std::string part_file(const std::string& dir, const ColumnRange& c) {
  return dir + "/cols-" + std::to_string(c.first) + "-" + std::to_string(c.last) + ".h5";
}

std::vector<ColumnRange> SweepPartsDir::finished() const {
  return parts_;
}

void SweepPartsDir::put(const PartResult& part) {
  write_sweep_part(part_file(dir_, part.columns), job_, part, identity_);
  parts_.push_back(part.columns);
}

std::vector<LaneStart> SweepPartsDir::carry(int64_t boundary, bool ascending) const {
  for (const ColumnRange& c : parts_)
    if ((ascending ? c.last : c.first) == boundary)
      return read_part_carry(H5Reader(part_file(dir_, c)), job_.rows(), job_.model.modes);
  throw IoError(dir_ + ": no finished part ends at column " + std::to_string(boundary) + " to continue from");
}

void SweepPartsDir::scan() {
  parts_.clear();
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_, ec)) {
    const std::string name = e.path().filename().string();
    ColumnRange c;
    if (name.find(".partial-") != std::string::npos) // a part a killed run did not finish
      fs::remove(e.path(), ec);
    else if (parse_part_name(name, c))
      parts_.push_back(c);
  }
}

MergeResult SweepPartsDir::merge_into(const std::string& out, const MergeOptions& opt) {
  scan();
  std::vector<std::string> inputs;
  for (const ColumnRange& c : parts_) inputs.push_back(part_file(dir_, c));
  return merge_sweep_files(dir_ + "/" + kJobFile, inputs, out, opt);
}

SweepPartsWriter::SweepPartsWriter(const std::string& out, const SweepJob& job, std::string identity)
    : dir_(parts_dir_of(out)), identity_(std::move(identity)), job_(job) {}

void SweepPartsWriter::put(const PartResult& part) {
  write_sweep_part(part_file(dir_, part.columns), job_, part, identity_);
}

std::vector<LaneStart> SweepPartsWriter::carry(int64_t, bool) const {
  throw IoError(dir_ + ": a continuation's carry is read by the rank that holds the directory");
}

void SweepPartsDir::remove() {
  if (lock_fd_ >= 0) ::close(lock_fd_);
  lock_fd_ = -1;
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

} // namespace vs
