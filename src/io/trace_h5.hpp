// The trace output file: one lane's sampled time history and exact switch times (docs/sweep-schema.md).
#pragma once

#include "kernels/trace.hpp"
#include "model/modal_model.hpp"

#include <string>
#include <utility>
#include <vector>

namespace vs {

/// Writes a trace atomically; `provenance` becomes the attributes of /provenance (command line, host, time).
void write_trace_h5(const std::string& path, const ModalModel& model, const LaneSpec& lane, const KernelConfig& cfg,
                    const Trace& tr, const std::string& params_toml,
                    const std::vector<std::pair<std::string, std::string>>& provenance = {});

} // namespace vs
