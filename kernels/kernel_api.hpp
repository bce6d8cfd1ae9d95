// Public interface of the ensemble kernel: lanes in, impacts out.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace vs {

struct ModalModel; ///< model/modal_model.hpp (kept out of this header: the per-ISA kernels must not see Eigen)

/// One lane: an excitation frequency with its own amplitude, damping, clearance and initial state.
struct LaneSpec {
  double omega_star = 1; ///< excitation frequency / omega_1
  double accel = 9.81;   ///< base acceleration amplitude A = e0 omega^2 (m/s^2)
  double xi0 = 0.01, xi1 = 0.01;
  double c = 0; ///< clearance (m); < 0 is a preload
};

/// Knobs of the kernel that are the same for every lane of a run.
struct KernelConfig {
  int transient = 100;             ///< excitation periods run before recording
  int record = 50;                 ///< excitation periods recorded
  int steps_per_period = 32;       ///< grid of the propagate-and-check loop (no effect on accuracy)
  int max_impacts_per_period = 16; ///< recording capacity per lane; beyond it the lane is flagged
  double safety = 1.0;             ///< factor on the rigorous curvature bound of the event detector (>= 1 is safe)
  double graze_resolution = 1e-12; ///< penetrations below this fraction of the gap's scale are not contacts
  double root_tolerance = 0; ///< event-time tolerance as a fraction of the step; 0: 4 ulps of the step (full precision)
  int tangents = 0; ///< 0: none; 1: one Benettin vector (largest Lyapunov exponent); 2N: tangent matrix from identity
  int strobe = 0;   ///< stroboscopic states kept per lane: the last `strobe` period boundaries (period detection)
  bool group_steps = true;  ///< SIMD targets take event-free runs of steps in register groups (false: one by one)
  bool batch_events = true; ///< SIMD blocks handle their flagged lanes in lock step (false: one at a time)
  /// Modes that neither the forcing nor the contact reaches (model/excited_modes.hpp) are not propagated when every
  /// start is 0 in them and tangents <= 1: they stay 0, and the results carry them as 0; the Benettin vector starts in
  /// the excited modes, so `lyapunov` is their largest exponent (false: all N, the vector over all of them).
  bool drop_unexcited = true;
};

/// Initial state of a lane at t = 0 (default: rest in S0, or S1 when c < 0): state and eta, eta' (N each, d/dt*).
struct LaneStart {
  int32_t state = 0;
  std::vector<double> eta, eta_dot;
};

/// One recorded contact (all nondimensional, MODEL.md).
struct ImpactRecord {
  double time_star = 0;     ///< t* at the start of contact
  double impulse_star = 0;  ///< I* = I omega_1 / (k_b L)
  double duration_star = 0; ///< contact duration in t*
};

/// Why a lane stopped early (0 = ran to the end).
enum LaneStatus : int32_t {
  kLaneOk = 0,
  kLaneNonFinite = 1,      ///< the state became NaN or infinite
  kLaneImpactOverflow = 2, ///< more impacts than max_impacts_per_period * record
  kLaneEventStorm = 3,     ///< more than 1024 switches, or 4096 bisections unresolved, inside one step (chatter)
  kLaneNotRun = 4,         ///< the run was interrupted before this lane was computed
  kLaneDiverged = 5,       ///< the state grew beyond 1e6 times the linear response: the switch maps pumped energy in
};

/// Floating-point type the lanes are advanced in. LongDouble (x87 80-bit) runs on the scalar path only: the
/// high-precision reference of accuracy studies.
enum class Precision { Double, Float, LongDouble };

/// Instruction set a kernel is compiled for; Scalar is the reference (one lane at a time).
enum class Target { Scalar, SSE2, AVX2, AVX512, Best };

/// Where the lanes run: the CPU kernels (OpenMP, SIMD) or the GPU (kernels/cuda_backend.hpp).
enum class Backend { Cpu, Cuda };

/// Per-lane results of one call in CSR layout: lane l's impacts are impacts[offsets[l], offsets[l + 1]).
struct LaneResults {
  std::vector<int64_t> offsets;
  std::vector<ImpactRecord> impacts;
  std::vector<int32_t> status;
  std::vector<int64_t> switches; ///< state switches per lane over the whole run (diagnostic)
  /// State at the end of the run (a period boundary): [l], [l * N + i].
  std::vector<int32_t> final_state;
  std::vector<double> final_eta, final_eta_dot;
  /// Smallest |g| (m) at a turning point of the gap that did not switch state, over the record: how close the lane
  /// came to grazing. +inf when no turning point came within the detector's margin of zero.
  std::vector<double> approach;
  /// Amplitude of the gap's linear S0 response at the lane's frequency (m): the scale for `approach`.
  std::vector<double> gap_scale;
  /// tangents == 1: largest Lyapunov exponent per unit t* over the recorded periods, and the standard error of
  /// its estimate from 8 blocks of the record.
  std::vector<double> lyapunov, lyapunov_err;
  /// tangents > 1: final tangent vectors [l][j][2N] (d eta then d eta'); column j of the state-transition matrix.
  std::vector<double> tangent;
  /// strobe > 0: the last strobe period-boundary states, oldest first: [l][k][2N] and [l][k].
  std::vector<double> strobe;
  std::vector<int32_t> strobe_state;
  int modes_propagated = 0; ///< modes per state the kernel advanced: N, or fewer with drop_unexcited
};

/// Appends the lanes of `part` after those of `all` (CSR offsets shifted).
void append_results(LaneResults& all, const LaneResults& part);
/// The same, taking over part's storage when `all` holds no lanes yet.
void append_results(LaneResults& all, LaneResults&& part);

/// Calls of the batch event handler (kernels/batch_events.hpp) by run_lanes in this process so far (diagnostic).
int64_t batch_handler_calls();

/// Interruption and progress of one run_lanes call.
struct RunControl {
  /// Read before each block of lanes: once true, blocks not yet begun are not run (status kLaneNotRun, no impacts).
  const std::atomic<bool>* stop = nullptr;
  /// Called with the lanes finished so far (not always in order), from one thread of the team only.
  std::function<void(int64_t done)> progress;
};

/// Advances every lane through transient + record periods from rest (or from `starts`); fills `out`. Returns the
/// lanes run: all of them, or with `control->stop` set a prefix (later lanes marked kLaneNotRun).
int64_t run_lanes(const ModalModel& model, const std::vector<LaneSpec>& lanes, const KernelConfig& cfg,
                  Precision precision, Target target, LaneResults& out, const std::vector<LaneStart>* starts = nullptr,
                  const RunControl* control = nullptr);

/// Targets this CPU can run, Scalar first.
std::vector<Target> available_targets();

/// The target Best resolves to on this CPU.
Target best_target();

/// Lanes per batch of a target at a precision (1 for Scalar).
int batch_width(Target target, Precision precision);

/// Lower-case name of a target ("scalar", "sse2", "avx2", "avx512").
std::string target_name(Target target);

} // namespace vs
