// Reading, checking and writing parameter sets: presets, TOML config files and section.key=value overrides.
#pragma once

#include "model/params.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace vs {

/// An invalid, unknown or unreadable parameter; what() names the key, the offending value and what is
/// allowed.
struct ParamError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Builds a parameter set from a preset (empty: paper2007), then a TOML config file (empty: none), then
/// "section.key=value" overrides in order; resolves contact.kstar against the final structure and validates.
Params load_params(const std::string& preset, const std::string& config_path, const std::vector<std::string>& sets);

/// Throws ParamError for the first value outside its allowed range.
void validate(const Params& p);

/// The full parameter set as TOML text that load_params reads back exactly.
std::string to_toml(const Params& p);

} // namespace vs
