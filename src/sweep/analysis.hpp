// Per-lane response classification: period, impacts per cycle, Lyapunov exponent, Floquet multipliers, labels
// in the paper's terms, and the band summary of a sweep.
#pragma once

#include "kernels/kernel_api.hpp"
#include "model/modal_model.hpp"
#include "sweep/sweep.hpp"

#include <string>
#include <vector>

namespace vs {

/// Knobs of the classification (docs/analysis.md says how each indicator is computed).
struct AnalysisConfig {
  int pmax = 64;                 ///< longest period searched
  double period_tol = 1e-6;      ///< relative repeat tolerance of the stroboscopic state
  double chaos_sigma = 5;        ///< chaotic: lyapunov_max > chaos_sigma * its error and > chaos_floor
  double chaos_floor = 1e-4;     ///< per unit t*
  double bifurcation_tol = 0.05; ///< flip / fold flag: largest multiplier within this of -1 / +1
  double graze_tol = 1e-3;       ///< grazing flag: approach / gap scale below this
};

/// Class of a lane's response.
enum LabelCode : int32_t {
  kLabelNoContact = 0,  ///< periodic without impacts
  kLabelHarmonic = 1,   ///< P-n with one impact per n periods: the n-th harmonic
  kLabelFractional = 2, ///< P-m with m-1 impacts: the m/(m-1) fractional harmonic
  kLabelPeriodic = 3,   ///< any other P-p with q impacts
  kLabelQuasiPeriodic = 4,
  kLabelChaotic = 5,
  kLabelUnresolved = 6, ///< no period <= pmax and no positive exponent (long period or unfinished transient)
  kLabelFailed = 7,     ///< the lane did not run to the end (lane_status != 0)
};

/// Bifurcation proximity flags of a periodic lane.
enum BifurcationFlag : int32_t { kNoBifurcation = 0, kFlip = 1, kFold = 2 };

/// Everything the analysis adds per lane.
struct LaneAnalysis {
  int32_t period = 0, impacts_per_cycle = 0, label_code = kLabelUnresolved, bifurcation = kNoBifurcation;
  std::string label;
  double lyapunov = 0, lyapunov_err = 0;   ///< exact from Floquet on periodic lanes, else the Benettin estimate
  double lyapunov_benettin = 0;            ///< finite-time Benettin estimate over the record (every lane)
  double floquet_max = 0, floquet_arg = 0; ///< modulus and argument (rad) of the largest multiplier; 0 if period 0
  double graze_approach = 0;               ///< LaneResults::approach / gap_scale (inf: never near)
  bool grazing = false;                    ///< graze_approach < AnalysisConfig::graze_tol
};

/// A run of consecutive lanes with the same class.
struct Band {
  double omega_lo = 0, omega_hi = 0;
  int32_t label_code = 0, period = 0, impacts = 0, lanes = 0;
  std::string label;
};

/// Kernel settings an analyzed sweep needs on top of the user's (one tangent, a stroboscopic ring of 2 pmax).
KernelConfig analysis_kernel(KernelConfig cfg, const AnalysisConfig& a);

/// Smallest p <= pmax whose stroboscopic repeat holds (0 if none) for lane l of a run made with analysis_kernel.
int detect_period(const ModalModel& model, const LaneResults& r, int l, int strobe, const AnalysisConfig& a);

/// Classifies every lane of an analyzed sweep; runs the Floquet pass (2N tangents over p periods, double) for
/// the periodic lanes.
std::vector<LaneAnalysis> analyze_lanes(const ModalModel& model, const std::vector<LaneSpec>& lanes,
                                        const SweepSpec& spec, const SweepResult& run, const AnalysisConfig& a);

/// Monodromy matrix (2N x 2N, on (eta, eta')) of one lane over p periods from a start, by the exact tangent map.
Eigen::MatrixXd monodromy(const ModalModel& model, const LaneSpec& lane, const LaneStart& start, int p,
                          const KernelConfig& base);

/// Extends the band list by one lane (the next in frequency order): the last band grows or a new one begins.
void add_to_bands(std::vector<Band>& bands, double omega_star, const LaneAnalysis& a);

/// Consecutive lanes of equal class, in the order of the lanes.
std::vector<Band> band_summary(const std::vector<double>& omega_star, const std::vector<LaneAnalysis>& a);

/// Whether a lane's impacts may differ between instruction sets beyond rounding (docs/reliability.md): its class is
/// quasi-periodic, chaotic or unresolved, or it grazes or is near a bifurcation. Lanes that are none of these agree
/// to rounding between every target.
inline bool is_sensitive(int32_t label_code, int32_t bifurcation_flag, int32_t grazing_flag) {
  return label_code == kLabelQuasiPeriodic || label_code == kLabelChaotic || label_code == kLabelUnresolved ||
         bifurcation_flag != kNoBifurcation || grazing_flag != 0;
}

/// The paper's name for a class: "P-1, 1 impact (n = 1 harmonic)", "P-3, 2 impacts (3/2 fractional harmonic)", ...
std::string label_text(int32_t code, int period, int impacts);

} // namespace vs
