// Dimensions, coordinates and CF attributes of the sweep file (schema vibrosweep-sweep-1), so that it opens in
// xarray with named axes (docs/sweep-schema.md, "Reading with xarray").
#pragma once

#include "io/h5file.hpp"

#include <cstddef>
#include <string>

namespace vs {

/// The layout of a sweep's lanes, which annotate_sweep_scales checks the per-lane datasets against. Lane (c, k, i) =
/// (chain value c, start k, frequency i) is lane (c * starts + k) * frequencies + i.
struct SweepScales {
  std::size_t frequencies = 0; ///< n: frequencies of the grid
  std::size_t rows = 1;        ///< chains * starts; lanes = rows * frequencies
  std::string chain_key;       ///< the --chain parameter, for the units of /lanes/chain_values ("" if none)
};

/// Gives a finished sweep file (every dataset written, not yet committed) netCDF-4 dimensions and CF `units` and
/// `long_name` attributes. Rows == 1: /omega_star becomes the coordinate of every per-lane dataset's axis. Rows > 1:
/// per-lane datasets lie along a dimension `lane`; /omega_star is the coordinate `omega_star` if it holds the n
/// frequencies, else (one value per lane) it lies along `lane` too and the root's per-lane datasets name it in
/// their CF `coordinates` attribute. /impacts/offsets lies along /impacts/lane_edge (lanes + 1); the other
/// dimensions take the length of their datasets, which must agree: /impacts/impact, /bands/band,
/// /starts/chain_frequency, /precision_auto/block; /lanes/chain_values is a coordinate. Absent datasets are
/// skipped; a dataset whose length disagrees is an IoError naming it.
void annotate_sweep_scales(H5Writer& w, const SweepScales& s);

} // namespace vs
