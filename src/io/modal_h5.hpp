// The modal file: both contact states' modes, shapes and projection, as docs/modal-schema.md specifies.
#pragma once

#include "model/modal_model.hpp"
#include "model/modes.hpp"

#include <string>
#include <vector>

namespace vs {

/// The value of the root attribute `schema` of every modal file.
inline constexpr const char* kModalSchema = "vibrosweep-modal-1";

/// Writes ms atomically to path: modal data of both states, T01, and mode shapes sampled at grid_points (>=
/// 2) uniform x over [0, L] including both ends; params_toml is stored as the root attribute params_toml.
void write_modal_h5(const std::string& path, const ModeSet& ms, int grid_points, const std::string& params_toml);

/// Mode shapes of both states sampled at grid_points (>= 2) uniform x over [0, L] including both ends.
struct SampledShapes {
  std::vector<double> x;
  std::vector<double> shapes[2]; ///< per state, [mode * grid_points + j]
};

/// The shapes the modal file stores.
SampledShapes sample_shapes(const ModeSet& ms, int grid_points);

/// Reads a modal file (written by vibrosweep or by another code), validating it against the schema;
/// throws IoError naming the file and the offending object.
ModalModel read_modal_h5(const std::string& path);

} // namespace vs
