#include "io/sweep_parts.hpp"

#include <cstdio>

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

SweepPartsDir::SweepPartsDir(const std::string& out, const SweepJob& job, const SweepRunInfo& info, bool resume)
    : dir_(out, info.identity, "vibrosweep-sweep-job-1", resume), identity_(info.identity), job_(job) {
  if (resume) {
    const H5Reader f(dir_.job_file());
    if (f.read_int_attr("/", "slice_first") != job.slice.first || f.read_int_attr("/", "slice_last") != job.slice.last)
      throw IoError("--resume: the run in " + dir_.path() + " computes other --lanes");
  } else {
    write_sweep_info(dir_.job_file(), job, info);
  }
  scan();
}

void SweepPartsDir::scan() {
  parts_.clear();
  ColumnRange c;
  for (const std::string& name : dir_.finished_files())
    if (parse_part_name(name, c)) parts_.push_back(c);
}

std::string part_file(const std::string& dir, const ColumnRange& c) {
  return dir + "/cols-" + std::to_string(c.first) + "-" + std::to_string(c.last) + ".h5";
}

std::vector<ColumnRange> SweepPartsDir::finished() const {
  return parts_;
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
  std::vector<std::string> inputs;
  for (const ColumnRange& c : parts_) inputs.push_back(part_file(dir_.path(), c));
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
