// The mount monitor: notices from ordinary driving that the compass's mounting has moved since
// the committed calibration. It accumulates the SENSOR-frame field like a calibration swing does
// (the plane fit's sufficient statistics, calib/plane_fit.hpp), but only from samples taken
// while the carrier turns (heading rate from consecutive samples) and is nearly level (the
// device's tilt where it has one, else a bound on the out-of-plane residual). The turning is cut
// into blocks of `block_turning_deg`; the window is the last `window_blocks` blocks, so data
// older than that much accumulated turning is forgotten. From the window it estimates alpha and
// beta with a 1-sigma that includes the block-to-block scatter (road grades and banking move a
// block's plane, not only the sensor noise), and a two-sided CUSUM per angle on the independent
// blocks' standardized differences from the committed angles decides Consistent /
// ShiftSuspected / Unknown. Where the device reports its tilt, the long-run mean of the
// measured down direction (roads are level on average) is a second, independent estimate.
//
// Frames and angles: docs/conventions.md (body z in the sensor frame n = M e_z; alpha, beta in
// radians). Field units: the input's (the gateway uses microtesla). Time: `t_s`, seconds of any
// monotonic clock, injected. Pure: no I/O, no clocks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

#include <Eigen/Core>
#include <boost/circular_buffer.hpp>

#include "calib/calibration_reference.hpp"
#include "calib/compensation.hpp"
#include "calib/cusum.hpp"
#include "calib/misalignment.hpp"
#include "calib/plane_fit.hpp"

namespace cgw::calib {

struct MountMonitorSettings {
  double min_turn_rate_deg_s = 3.0;   // slower is straight driving (no plane information)
  double max_turn_rate_deg_s = 90.0;  // faster is a glitch, not a turn
  double max_sample_gap_s = 1.0;      // a longer gap breaks the heading-rate estimate
  // The heading rate is taken over this baseline before AND after a sample (so the decision
  // lags by it): from consecutive samples at 8 Hz the heading's noise alone (0.3 uT on 20 uT:
  // about 1 deg per sample) would look like turning, and a rate only from the past would let
  // the first samples after a turn, on the next stretch of road and its own tilt, in.
  double rate_baseline_s = 1.0;
  // The input rate the sample ring is sized for at construction (it grows beyond, once).
  double expected_max_rate_hz = 128.0;
  // Carrier tilt allowed against the committed body z (device tilt), or the out-of-plane
  // residual it implies (radius * sin) when the device reports no tilt. Generous on purpose:
  // the pooled fit is not biased by a road's tilt (each turn keeps its own offset), but a gate
  // that binds selects headings and roads by the very shift being measured, which biases it.
  // So it only drops the wild (a steep ramp, a car on a lift); it also bounds the shift the
  // monitor can see (a shift beyond it minus the road's tilt is gated out).
  double max_carrier_tilt_deg = 10.0;
  double block_turning_deg = 360.0;  // turning per independent block
  std::size_t window_blocks = 12;    // forgetting horizon: window_blocks * block_turning_deg
  std::size_t min_blocks = 4;        // before this many blocks: Unknown
  CusumSettings cusum{0.5, 10.0};
  double disagreement_sigmas = 4.0;  // magnetic vs tilt estimate
};

enum class MountState : std::uint8_t { unknown = 0, consistent = 1, shift_suspected = 2 };

struct MountEstimate {
  Misalignment misalignment;  // radians
  double sigma_alpha_rad = 0.0;
  double sigma_beta_rad = 0.0;
  std::size_t blocks = 0;
};

struct MountMonitorCounters {
  std::uint64_t samples = 0;
  std::uint64_t turning = 0;        // passed the turn-rate gate
  std::uint64_t accepted = 0;       // passed every gate
  std::uint64_t rejected_tilt = 0;  // turning but not level
  std::uint64_t blocks = 0;         // completed since the reference was set
  double turning_deg = 0.0;         // accepted turning since the reference was set
};

struct MountMonitorStatus {
  MountState state = MountState::unknown;
  std::optional<MountEstimate> magnetic;  // from the window's field samples
  std::optional<MountEstimate> tilt;      // from the long-run mean device tilt
  bool estimates_disagree = false;
  double window_turning_deg = 0.0;  // accepted turning in the window, current block included
  double cusum_alpha = 0.0;         // the larger one-sided statistic, sigma units
  double cusum_beta = 0.0;
  MountMonitorCounters counters;
};

class MountMonitor {
 public:
  MountMonitor(MountMonitorSettings settings, CalibrationReference reference) noexcept;

  // A new committed calibration: everything accumulated so far belonged to the old one.
  void set_reference(const CalibrationReference& reference) noexcept;
  const CalibrationReference& reference() const noexcept { return ref_; }
  const MountMonitorSettings& settings() const noexcept { return s_; }

  // One sample. Returns true when it completed a block (the status changed meaningfully).
  bool add(double t_s, const Eigen::Vector3d& field_sensor, const SensorTilt& tilt = {}) noexcept;

  const MountMonitorStatus& status() const noexcept { return status_; }

  // The in-control observations (blocks) per false ShiftSuspected of the thresholds.
  double false_alarm_arl_blocks() const noexcept;

 private:
  struct Block {
    PooledScatter field;  // one group per uninterrupted run of accepted samples
    Eigen::Vector3d down_sum = Eigen::Vector3d::Zero();
    std::size_t down_count = 0;
    double turning_deg = 0.0;
    std::optional<PlaneFit> fit;  // when complete
    double z_alpha = 0.0;         // its standardized differences, as the CUSUMs saw them
    double z_beta = 0.0;
  };

  void close_block() noexcept;
  void end_segment() noexcept;
  struct Pending {
    double t_s;
    double unwrapped_deg;
    Eigen::Vector3d field;
    SensorTilt tilt;
  };
  // Decides history_[i] with the rates before and after it; true when a block closed.
  bool decide(std::size_t i) noexcept;
  void update_window_estimates() noexcept;

  MountMonitorSettings s_;
  CalibrationReference ref_;
  Eigen::Vector3d n_ref_;
  Eigen::Matrix3d body_from_sensor_;
  // The samples within the rate baselines: a ring that grows (doubling) only until it holds
  // two baselines at the input's rate, so a sample costs no allocation after the first seconds.
  boost::circular_buffer<Pending> history_;
  std::size_t next_ = 0;  // the first undecided sample in history_
  PlaneSums segment_;
  Block current_;
  std::deque<Block> window_;
  TwoSidedCusum cusum_alpha_;
  TwoSidedCusum cusum_beta_;
  bool cusum_started_ = false;
  MountMonitorStatus status_;
};

// The sensor-frame down direction the device's tilt implies (accelerometer first), unit.
std::optional<Eigen::Vector3d> sensor_down(const SensorTilt& tilt) noexcept;

}  // namespace cgw::calib
