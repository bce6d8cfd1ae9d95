// Error of one run's contacts against a reference run's, over a chosen set of lanes.
#pragma once

#include "kernels/kernel_api.hpp"

#include <cstdint>
#include <vector>

namespace vs::tradeoff {

/// Contacts per lane (lane l's recorded impacts in time order).
using Impacts = std::vector<std::vector<ImpactRecord>>;

/// The contacts of every lane of a kernel run, one vector per lane.
Impacts per_lane(const LaneResults& r);

/// Differences of a run from the reference on the compared lanes.
struct RunError {
  double impulse_rel = 0; ///< max over lanes of max_k |I_k - I_k^ref| / max_k |I_k^ref|
  double time_rel = 0;    ///< max over lanes and contacts of |t_k - t_k^ref| / excitation period
  int mismatched = 0;     ///< compared lanes whose contact count differs from the reference's (left out above)
};

/// How the contacts of a run are paired with the reference's.
struct Pairing {
  const std::vector<int32_t>* status = nullptr; ///< per lane; a lane not kLaneOk counts as mismatched
  int offset = 0; ///< `got`'s clock runs this many periods ahead of the reference's (from rest against settled)
  /// Per lane, the response period p of a P-p orbit; when given, each reference contact is paired with the nearest
  /// one of `got` after a shift by m whole periods, |m| < p, the m whose larger relative error (time or impulse) is
  /// smallest among those that pair at least half the contacts: two runs of different models can settle on
  /// different phases of the same P-p orbit. Otherwise contact k pairs with contact k.
  const std::vector<int32_t>* period = nullptr;
};

/// The error of `got` against `ref` on lanes `used` (indices into `lanes`, which give each lane's period).
RunError run_error(const Impacts& got, const Impacts& ref, const std::vector<int>& used,
                   const std::vector<LaneSpec>& lanes, const Pairing& pairing = {});

} // namespace vs::tradeoff
