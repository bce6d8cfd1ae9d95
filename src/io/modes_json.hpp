// `vibrosweep modes --json`: the modal precomputation as one JSON object.
#pragma once

#include "model/modes.hpp"

#include <string>

namespace vs {

/// The modes of both states, T01 and the scales as one JSON object on one line (a NaN or an infinity is null, so
/// the text is valid JSON whatever the values).
std::string modes_json(const ModeSet& ms);

} // namespace vs
