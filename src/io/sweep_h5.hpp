// The sweep output file: impacts of every lane in CSR layout plus the run's metadata (docs/sweep-schema.md).
#pragma once

#include "model/modal_model.hpp"
#include "sweep/analysis.hpp"
#include "sweep/mode_selection.hpp"
#include "sweep/multistart.hpp"
#include "sweep/precision_selection.hpp"
#include "sweep/sweep.hpp"

#include <string>

namespace vs {

/// How lanes are laid out: lane (c, k, i) = (chain value c, start k, frequency i) is lane (c * starts + k) * n + i.
struct LaneLayout {
  int chains = 1, starts = 1, frequencies = 0;
  std::string chain_key;
  std::vector<double> chain_values;
  std::vector<int32_t> chain_index, start_index, frequency_index;
  std::string continuation; ///< "", "up" or "down"
};

/// What the sweep file records about the run besides the lanes.
struct SweepMeta {
  LaneLayout layout;
  const MultiStart* multistart = nullptr;
  std::string params_toml;
  std::string modal_source;                            ///< "exact" or the modal file it was read from
  std::string device;                                  ///< the GPU's name (--backend cuda)
  const std::vector<LaneAnalysis>* analysis = nullptr; ///< per-lane classification, if --analyze
  const std::vector<Band>* bands = nullptr;
  AnalysisConfig analysis_config;
  const ModeSelection* modes_auto = nullptr;          ///< evidence of --modes auto
  const PrecisionSelection* precision_auto = nullptr; ///< per-lane precision of --precision auto
  int compress = 1;                                   ///< gzip level 0..9 of the byte-shuffled impact arrays
};

/// Writes the sweep atomically; an incomplete result is committed with complete = 0.
void write_sweep_h5(const std::string& path, const ModalModel& model, const SweepSpec& spec, const SweepResult& result,
                    const SweepMeta& meta);

} // namespace vs
