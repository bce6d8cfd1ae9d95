// The map file (schema vibrosweep-map-1): period, impacts per cycle, class, Lyapunov exponent, largest Floquet
// multiplier and peak impulse over (omega*, one parameter), written as rows finish into OUT.parts and merged.
#pragma once

#include "io/run_dir.hpp"
#include "sweep/sweep_job.hpp"

#include <memory>
#include <string>
#include <vector>

namespace vs {

/// What a map file records about its run besides the cells.
struct MapRunInfo {
  std::vector<double> x, y; ///< omega* and the parameter's values
  std::string y_key;
  std::string params_toml; ///< the base parameter set
  int transient = 0, record = 0, pmax = 0;
  std::string identity; ///< every input that decides the results (job_identity of the base row, the axes)
};

/// The parts directory of a map: one part file per finished (row, column range).
class MapPartsDir {
public:
  /// Fresh or resumed as RunDir says; writes the job file when fresh.
  MapPartsDir(const std::string& out, const MapRunInfo& info, bool resume);
  ~MapPartsDir();

  /// The store of row r's parts (the row's SweepJob runs into it).
  PartStore& row(int r);
  /// Merges the finished parts on disk (other processes' included; cells not run: class failed, zeros) into `out`;
  /// complete when every cell is there.
  bool merge_into(const std::string& out, const std::vector<std::pair<std::string, std::string>>& provenance);
  /// Deletes the directory (after a complete merge).
  void remove() { dir_.remove(); }
  /// The directory's path.
  const std::string& path() const { return dir_.path(); }

private:
  class RowStore;
  void scan(); ///< the finished parts on disk, per row
  RunDir dir_;
  std::string out_;
  MapRunInfo info_;
  std::vector<std::unique_ptr<RowStore>> rows_;
};

/// The cells of a map row's part, as the map file stores them.
struct MapCells {
  std::vector<int32_t> period, impacts_per_cycle, label_code;
  std::vector<double> lyapunov_max, floquet_max, impulse_max; ///< impulse_max: largest recorded I* (0: no impacts)
};

/// A part's cells from its analysis and impacts.
MapCells map_cells(const PartResult& part);

/// Writes row `row`'s finished part into the parts directory of `out` (any process; the directory's owner merges).
void write_map_part(const std::string& out, int row, const PartResult& part, const std::string& identity);

} // namespace vs
