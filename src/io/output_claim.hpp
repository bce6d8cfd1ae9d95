// The claim a run holds on its output path while it computes: "OUT.partial-<pid>" exists from the start, so that a
// second run on the same OUT is refused instead of silently replacing the first one's file, and the partial files of
// killed runs are deleted.
#pragma once

#include <string>

namespace vs {

/// Deletes OUT's partial files ("OUT.partial-<pid>") whose process is gone (a SIGKILL during a write).
void remove_stale_partials(const std::string& out);

/// A claim on an output path: created before any work, released (its empty partial file deleted) when destroyed.
/// H5Writer later writes the same partial file (same pid) and renames it to OUT on commit.
class OutputClaim {
public:
  /// Deletes stale partial files of `out` and creates this process's; an IoError when another live process holds a
  /// partial file of `out` (another run is writing it) or when the file cannot be created.
  explicit OutputClaim(std::string out);
  /// Deletes this process's partial file if it is still there (nothing was committed).
  ~OutputClaim();
  OutputClaim(const OutputClaim&) = delete;
  OutputClaim& operator=(const OutputClaim&) = delete;

private:
  std::string partial_;
};

} // namespace vs
