#include "io/sweep_parts.hpp"

#include <cstdio>
#include <filesystem>

namespace vs {

namespace {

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

namespace {

constexpr const char* kPrior = "prior.h5"; // a stopped run's output, resumed from after its parts were deleted

// Whether --resume must continue from `out` itself: no parts directory, and out a stopped run's file of this job.
bool resume_from_output(const std::string& out, const SweepJob& job, const std::string& identity, bool resume) {
  std::error_code ec;
  if (!resume || std::filesystem::exists(parts_dir_of(out), ec) || !std::filesystem::exists(out, ec)) return false;
  const H5Reader f(out);
  if (!f.has_attr("/", "schema") || f.read_string_attr("/", "schema") != "vibrosweep-sweep-1" ||
      !f.has_attr("/", "identity"))
    throw IoError("--resume: " + out + " is not a sweep file of this version of vibrosweep; nothing to resume");
  if (f.read_int_attr("/", "complete") == 1) throw IoError("--resume: " + out + " is complete; nothing to resume");
  if (f.read_string_attr("/", "identity") != identity)
    throw IoError("--resume: this command differs from the run that wrote " + out + " (its identity attribute)");
  if (sweep_file_columns(f) != job.slice) throw IoError("--resume: " + out + " holds other --lanes");
  if (!job.continuation.empty())
    throw IoError("--resume: " + out + " holds no end states to continue a --continuation from; rerun it");
  return true;
}

} // namespace

SweepPartsDir::SweepPartsDir(const std::string& out, const SweepJob& job, const SweepRunInfo& info, bool resume)
    : SweepPartsDir(out, job, info, resume, resume_from_output(out, job, info.identity, resume)) {}

SweepPartsDir::SweepPartsDir(const std::string& out, const SweepJob& job, const SweepRunInfo& info, bool resume,
                             bool from_output)
    : dir_(out, info.identity, "vibrosweep-sweep-job-1", resume && !from_output), identity_(info.identity), job_(job) {
  // A fresh directory whose job file cannot be written (a full disk) is not left behind: it holds nothing to resume.
  const auto write_job = [&] {
    try {
      write_sweep_info(dir_.job_file(), job, info);
    } catch (...) {
      dir_.remove();
      throw;
    }
  };
  if (from_output) { // the stopped run's file becomes the first input of the parts
    write_job();
    std::error_code ec;
    std::filesystem::rename(out, dir_.file(kPrior), ec);
    if (ec) throw IoError(out + ": cannot move into " + dir_.path() + " (" + ec.message() + ")");
  } else if (resume) {
    const H5Reader f(dir_.job_file());
    if (f.read_int_attr("/", "slice_first") != job.slice.first || f.read_int_attr("/", "slice_last") != job.slice.last)
      throw IoError("--resume: the run in " + dir_.path() + " computes other --lanes");
  } else {
    write_job();
  }
  scan();
}

void SweepPartsDir::scan() {
  parts_.clear();
  prior_.clear();
  ColumnRange c;
  for (const std::string& name : dir_.finished_files())
    if (parse_part_name(name, c)) {
      try { // a part damaged after it was written (a disk fault, a hand edit) is computed again
        const H5Reader f(dir_.file(name));
        if (f.read_string_attr("/", "identity") != identity_) throw IoError(f.path() + ": made by another run");
        parts_.push_back(c);
      } catch (const IoError& e) {
        std::fprintf(stderr, "vibrosweep: warning: %s; its lanes are computed again\n", e.what());
        std::error_code ec;
        std::filesystem::remove(dir_.file(name), ec);
      }
    } else if (name == kPrior)
      prior_ = finished_columns(H5Reader(dir_.file(kPrior)));
}

std::vector<ColumnRange> SweepPartsDir::finished() const {
  std::vector<ColumnRange> all = parts_;
  all.insert(all.end(), prior_.begin(), prior_.end());
  return all;
}

std::string part_file(const std::string& dir, const ColumnRange& c) {
  return dir + "/cols-" + std::to_string(c.first) + "-" + std::to_string(c.last) + ".h5";
}

void SweepPartsDir::put(const PartResult& part) {
  write_sweep_part(part_file(dir_.path(), part.columns), job_, part, identity_);
  parts_.push_back(part.columns);
}

std::vector<LaneStart> SweepPartsDir::carry(int64_t boundary, bool ascending) const {
  for (const ColumnRange& c : parts_)
    if ((ascending ? c.last : c.first) == boundary)
      return read_part_carry(H5Reader(part_file(dir_.path(), c)), job_.rows(), job_.model.modes);
  throw IoError(dir_.path() + ": no finished part ends at column " + std::to_string(boundary) + " to continue from");
}

MergeResult SweepPartsDir::merge_into(const std::string& out, const MergeOptions& opt) {
  scan();
  std::vector<MergeInput> inputs;
  for (const ColumnRange& c : parts_) inputs.push_back({part_file(dir_.path(), c), {}});
  if (!prior_.empty()) inputs.push_back({dir_.file(kPrior), prior_});
  return merge_sweep_files(dir_.job_file(), inputs, out, opt);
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
  dir_.remove();
}

} // namespace vs
