// The evidence of `--modes auto` and `--precision auto` in the sweep file (docs/sweep-schema.md).
#pragma once

#include "io/h5file.hpp"
#include "sweep/mode_selection.hpp"
#include "sweep/precision_selection.hpp"

namespace vs {

/// Writes the group /modes_auto: the choice, the candidates and the error of each against the reference.
void write_mode_selection(H5Writer& w, const ModeSelection& s);

/// Writes /precision_used (per lane: 0 double, 1 float) and the group /precision_auto (the rule and each block's
/// sample).
void write_precision_selection(H5Writer& w, const PrecisionSelection& s);

/// Reads back what write_precision_selection wrote (per lane and per block; the samples' lanes and errors too).
PrecisionSelection read_precision_selection(const H5Reader& f);

} // namespace vs
