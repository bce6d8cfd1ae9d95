// The sweep output file: impacts of every lane in CSR layout plus the run's metadata (docs/sweep-schema.md).
#pragma once

#include "model/modal_model.hpp"
#include "sweep/analysis.hpp"
#include "sweep/sweep.hpp"

#include <string>

namespace vs {

/// What the sweep file records about the run besides the lanes.
struct SweepMeta {
  std::string params_toml;
  std::string modal_source;                         ///< "exact" or the modal file it was read from
  const std::vector<LaneAnalysis>* analysis = nullptr; ///< per-lane classification, if --analyze
  const std::vector<Band>* bands = nullptr;
  AnalysisConfig analysis_config;
};

/// Writes the sweep atomically; an incomplete result is committed with complete = 0.
void write_sweep_h5(const std::string& path, const ModalModel& model, const SweepSpec& spec,
                    const SweepResult& result, const SweepMeta& meta);

} // namespace vs
