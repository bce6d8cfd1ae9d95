// The directory a long run keeps its finished parts in (OUT.parts/): created fresh or reopened to resume, locked by
// the run that writes it, its job file's identity compared with the command's before any part is reused.
#pragma once

#include <string>
#include <vector>

namespace vs {

/// OUT.parts/ of an output path, locked while this object lives.
class RunDir {
public:
  /// Fresh (resume = false): refuses an existing directory (an interrupted run that --resume would continue) and
  /// creates it. Resume: requires it, and a job file of schema `job_schema` whose identity equals `identity` (else
  /// an IoError naming the first differing line). Either way it takes the lock (refused while another run holds it)
  /// and removes OUT's partial files left by killed processes.
  RunDir(const std::string& out, const std::string& identity, const std::string& job_schema, bool resume);
  /// Releases the lock (the directory stays unless remove() ran).
  ~RunDir();
  RunDir(const RunDir&) = delete;
  RunDir& operator=(const RunDir&) = delete;

  const std::string& path() const { return dir_; }                              ///< the directory
  std::string job_file() const { return dir_ + "/job.h5"; }                     ///< the run's description
  std::string file(const std::string& name) const { return dir_ + "/" + name; } ///< a file in the directory
  /// The names of the finished files in the directory; the temporaries of killed writers are deleted.
  std::vector<std::string> finished_files() const;
  /// Deletes the directory and everything in it (after a complete merge).
  void remove();

private:
  std::string dir_;
  int lock_fd_ = -1;
};

/// The parts directory of an output path: "<out>.parts".
std::string parts_dir_of(const std::string& out);

} // namespace vs
