// Dimensions, coordinates and CF attributes of the map file (schema vibrosweep-map-1, docs/analysis.md), so that it
// opens in xarray with named axes (docs/sweep-schema.md, "Reading with xarray").
#pragma once

#include "io/h5file.hpp"

#include <string>

namespace vs {

/// The CF units and long name of a parameter key of `map --y` or `sweep --chain` (e.g. contact.k: "N/m"); an unknown
/// key gives units "" and the key as its long name.
struct ParamUnits {
  std::string units, long_name;
};
ParamUnits param_units(const std::string& key);

/// Makes /x (omega*) and /y (the parameter y_key) the coordinates of a map file's [ny][nx] datasets (dimensions
/// y, x) and of /modes_propagated [ny], with CF units and long names; call once every dataset is written, before
/// the commit.
void annotate_map_scales(H5Writer& w, const std::string& y_key);

} // namespace vs
