// The band table of an analyzed sweep as text for the terminal: a summary whose length does not grow with the
// number of bands, or the full table (every band).
#pragma once

#include "sweep/analysis.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace vs {

/// A class's name without period detail: "harmonic (P-n, 1 impact)", "chaotic", ... (label_text's classes).
std::string label_class_text(int32_t code);

/// The bands of a sweep of `lanes` lanes written to `file`, as lines ending in '\n'. full: every band, one line
/// each, in the columns "omega* from", "to", "lanes", "response". Otherwise a summary: per class (label_code) its
/// lanes, share of `lanes` and bands, then the 10 widest bands (most lanes) in frequency order, then a line naming
/// /bands in `file` and `--bands` for the full table.
std::string band_report(const std::vector<Band>& bands, int64_t lanes, const std::string& file, bool full);

} // namespace vs
