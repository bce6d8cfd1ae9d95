// `--modes auto`: the smallest mode count whose impact spectrum over the sweep's band agrees with a larger one
// (the relative-convergence study of Ervin & Wickert 2007, Fig. 6), decided on a pilot subset of the frequencies.
#pragma once

#include "kernels/kernel_api.hpp"
#include "model/modal_model.hpp"
#include "sweep/sweep.hpp"

#include <atomic>
#include <vector>

namespace vs {

/// Knobs of the automatic mode count (docs/model-selection.md).
struct ModeSelectionConfig {
  double tol = 0.02;  ///< largest allowed spectrum error, as a fraction of the pilot's largest peak impulse
  int max_modes = 24; ///< largest candidate; it is the reference the others are compared with
  int pilot = 32;     ///< pilot frequencies taken from the sweep's grid
};

/// The choice and its evidence.
struct ModeSelection {
  int chosen = 0;    ///< modes per state for the sweep; 0 if `stop` interrupted the pilot
  int reference = 0; ///< the largest candidate
  double tol = 0;
  bool converged = false;      ///< the reference's next smaller candidate already meets tol
  std::vector<int> candidates; ///< ascending, ending with the reference
  std::vector<double> error;   ///< spectrum error of each candidate against the reference (0 for itself; NaN: not run)
  std::vector<double> worst_omega; ///< pilot frequency of each candidate's largest error (0 for the reference)
  std::vector<double> top_omega0, top_omega1; ///< highest natural frequency kept per state, in omega*
  std::vector<double> pilot_omega;            ///< the pilot frequencies
  std::vector<int32_t> pilot_used;            ///< 1: the pilot lane counts; 0: the reference is not periodic
  std::vector<double> pilot_peak;             ///< the reference's peak impulse per pilot lane
  double seconds = 0;
};

/// Candidate mode counts 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64, 96 up to max_modes, and max_modes itself.
std::vector<int> mode_candidates(int max_modes);

/// Indices of `pilot` grid points spread evenly over a grid of n (the middle of n / pilot equal groups; all if fewer).
std::vector<size_t> pilot_indices(size_t n, int pilot);

/// The first N modes of each state of a model (T01 cut to N x N): the model solve_modes gives for N.
ModalModel truncate_modes(const ModalModel& model, int N);

/// Largest recorded impulse I* of each lane (0 for a lane without impacts).
std::vector<double> peak_impulses(const LaneResults& r);

/// max over used lanes of |peak - reference| / (largest reference peak over used lanes); a lane that failed
/// counts as a full disagreement (1). 0 if no lane is used or no reference lane has impacts.
double spectrum_error(const std::vector<double>& peak, const std::vector<int32_t>& status,
                      const std::vector<double>& reference, const std::vector<int32_t>& used, size_t* worst = nullptr);

/// Runs the pilot lanes (from rest, double precision, the sweep's transient and record) for every candidate N
/// of `full` (which holds at least max_modes modes; fewer cap the candidates), from the reference downward until
/// one misses tol, and picks the smallest N whose error and every larger candidate's error are <= tol. Only pilot
/// lanes whose reference response repeats with a period <= 64 to tol / 10 count: chaotic, quasi-periodic and
/// unfinished responses have no peak impulse that converges pointwise.
ModeSelection select_modes(const ModalModel& full, const std::vector<LaneSpec>& pilot_lanes, const SweepSpec& spec,
                           const ModeSelectionConfig& cfg, const std::atomic<bool>& stop);

} // namespace vs
