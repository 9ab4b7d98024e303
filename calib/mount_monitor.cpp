#include "calib/mount_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "calib/attitude.hpp"
#include "calib/units.hpp"

namespace cgw::calib {
namespace {

// The standard deviation of a series of independent blocks from its successive differences:
// 1.4826 / sqrt(2) * median |x[i] - x[i-1]|. A remount is one step in the series, so it spoils
// one difference, where it would inflate the spread about the mean (or the median) of a window
// that holds blocks from both mounts.
double robust_sd(const std::vector<double>& series) noexcept {
  if (series.size() < 2) return 0.0;
  std::vector<double> v;
  for (std::size_t i = 1; i < series.size(); ++i)
    v.push_back(series[i] - series[i - 1]);
  const auto median = [](std::vector<double>& x) {
    const std::size_t mid = x.size() / 2;
    std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(mid), x.end());
    double m = x[mid];
    if (x.size() % 2 == 0) {
      m = 0.5 * (m + *std::max_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(mid)));
    }
    return m;
  };
  for (double& x : v)
    x = std::abs(x);
  return 1.4826 / std::sqrt(2.0) * median(v);
}

double combined(double a, double b) noexcept {
  return std::sqrt(a * a + b * b);
}

}  // namespace

std::optional<Eigen::Vector3d> sensor_down(const SensorTilt& tilt) noexcept {
  if (tilt.accel_sensor && tilt.accel_sensor->allFinite() && tilt.accel_sensor->norm() > 0.0) {
    return Eigen::Vector3d(-tilt.accel_sensor->normalized());  // specific force points up
  }
  if (tilt.pitch_sensor_deg && tilt.roll_sensor_deg && std::isfinite(*tilt.pitch_sensor_deg) &&
      std::isfinite(*tilt.roll_sensor_deg)) {
    return down_from_tilt(deg_to_rad(*tilt.pitch_sensor_deg), deg_to_rad(*tilt.roll_sensor_deg));
  }
  return std::nullopt;
}

MountMonitor::MountMonitor(MountMonitorSettings settings, CalibrationReference reference) noexcept
    : s_(settings),
      history_(static_cast<std::size_t>(
                   std::ceil(2.0 * settings.rate_baseline_s * settings.expected_max_rate_hz)) +
               8),
      cusum_alpha_(settings.cusum),
      cusum_beta_(settings.cusum) {
  set_reference(reference);
}

void MountMonitor::set_reference(const CalibrationReference& reference) noexcept {
  ref_ = reference;
  n_ref_ = body_z_in_sensor(reference.misalignment);
  body_from_sensor_ = sensor_from_body(reference.misalignment).transpose();
  history_.clear();
  next_ = 0;
  segment_ = {};
  current_ = {};
  window_.clear();
  cusum_alpha_.reset();
  cusum_beta_.reset();
  cusum_started_ = false;
  status_ = {};
}

double MountMonitor::false_alarm_arl_blocks() const noexcept {
  return cusum_false_alarm_arl(s_.cusum, 2);
}

void MountMonitor::end_segment() noexcept {
  current_.field.add_group(segment_);
  segment_ = {};
}

bool MountMonitor::add(double t_s, const Eigen::Vector3d& field_sensor,
                       const SensorTilt& tilt) noexcept {
  if (!field_sensor.allFinite() || !std::isfinite(t_s)) return false;
  if (!history_.empty() && !(t_s > history_.back().t_s)) return false;  // not monotonic
  ++status_.counters.samples;
  if (!history_.empty() && t_s - history_.back().t_s > s_.max_sample_gap_s) {
    // The rates across the gap are unknown: its undecided samples are dropped.
    end_segment();
    history_.clear();
    next_ = 0;
  }
  // The heading only serves the turn rate: the committed compensation, carrier assumed level (a
  // mount error of a few degrees changes the rate by far less than the gate's margin).
  const Eigen::Vector3d body = body_from_sensor_ * field_sensor;
  const double heading_deg = rad_to_deg(std::atan2(-body.y(), body.x()));
  const double unwrapped =
      history_.empty()
          ? heading_deg
          : history_.back().unwrapped_deg + wrap_180(heading_deg - history_.back().unwrapped_deg);
  if (history_.full()) history_.set_capacity(std::max<std::size_t>(64, 2 * history_.capacity()));
  history_.push_back({t_s, unwrapped, field_sensor, tilt});
  // The tilt estimate takes every sample of the drive, straight legs too: the more road the
  // mean covers, the nearer its grades and banking average to level.
  if (const std::optional<Eigen::Vector3d> down = sensor_down(tilt);
      down &&
      std::acos(std::clamp(down->dot(n_ref_), -1.0, 1.0)) <= deg_to_rad(s_.max_carrier_tilt_deg)) {
    current_.down_sum += *down;
    ++current_.down_count;
  }
  bool closed = false;
  while (next_ < history_.size() && t_s - history_[next_].t_s >= s_.rate_baseline_s) {
    closed = decide(next_) || closed;
    ++next_;
  }
  while (next_ > 0 && history_[next_ - 1].t_s - history_.front().t_s > s_.rate_baseline_s) {
    history_.pop_front();
    --next_;
  }
  return closed;
}

bool MountMonitor::decide(std::size_t i) noexcept {
  const Pending& p = history_[i];
  const Pending& last = history_.back();
  std::size_t j = 0;
  while (j < i && p.t_s - history_[j].t_s > s_.rate_baseline_s)
    ++j;
  const double back_span = p.t_s - history_[j].t_s;
  const double ahead_span = last.t_s - p.t_s;
  if (back_span < 0.5 * s_.rate_baseline_s || ahead_span < 0.5 * s_.rate_baseline_s) {
    end_segment();
    return false;
  }
  const double back_rate = (p.unwrapped_deg - history_[j].unwrapped_deg) / back_span;
  const double ahead_rate = (last.unwrapped_deg - p.unwrapped_deg) / ahead_span;
  const auto turning = [&](double r) {
    return std::abs(r) >= s_.min_turn_rate_deg_s && std::abs(r) <= s_.max_turn_rate_deg_s;
  };
  if (!turning(back_rate) || !turning(ahead_rate) || (back_rate > 0.0) != (ahead_rate > 0.0)) {
    end_segment();
    return false;
  }
  ++status_.counters.turning;

  const std::optional<Eigen::Vector3d> down = sensor_down(p.tilt);
  const double max_tilt_rad = deg_to_rad(s_.max_carrier_tilt_deg);
  const bool level = down ? std::acos(std::clamp(down->dot(n_ref_), -1.0, 1.0)) <= max_tilt_rad
                          : std::abs(n_ref_.dot(p.field) - ref_.plane_offset) <=
                                ref_.radius * std::sin(max_tilt_rad) + 3.0 * ref_.noise_sigma;
  if (!level) {
    ++status_.counters.rejected_tilt;
    end_segment();
    return false;
  }
  ++status_.counters.accepted;
  if (segment_.count == 0) segment_.origin = p.field;
  segment_.add(p.field);
  // The turning this sample stands for: the mean rate around it over one sample interval.
  const double dt = i > 0 ? p.t_s - history_[i - 1].t_s : 0.0;
  const double turn_deg = 0.5 * std::abs(back_rate + ahead_rate) * dt;
  current_.turning_deg += turn_deg;
  status_.window_turning_deg += turn_deg;
  status_.counters.turning_deg += turn_deg;
  if (current_.turning_deg < s_.block_turning_deg) return false;
  end_segment();
  close_block();
  return true;
}

void MountMonitor::close_block() noexcept {
  window_.push_back(current_);
  current_ = Block{};
  window_.back().fit = fit_plane(window_.back().field);
  if (!window_.back().fit) {
    window_.pop_back();
    return;
  }
  ++status_.counters.blocks;
  while (window_.size() > s_.window_blocks)
    window_.pop_front();
  update_window_estimates();
  if (window_.size() < s_.min_blocks) return;

  std::vector<double> alphas, betas;
  for (const Block& b : window_) {
    alphas.push_back(b.fit->misalignment.alpha_rad);
    betas.push_back(b.fit->misalignment.beta_rad);
  }
  const double sd_a = robust_sd(alphas), sd_b = robust_sd(betas);
  // Blocks not yet tested: all of the window when it first reaches min_blocks, else the new one.
  const std::size_t untested = cusum_started_ ? 1 : window_.size();
  cusum_started_ = true;
  for (std::size_t i = window_.size() - untested; i < window_.size(); ++i) {
    const PlaneFit& f = *window_[i].fit;
    const double za = (f.misalignment.alpha_rad - ref_.misalignment.alpha_rad) /
                      combined(std::max(f.sigma_alpha_rad, sd_a), ref_.sigma_alpha_rad);
    const double zb = (f.misalignment.beta_rad - ref_.misalignment.beta_rad) /
                      combined(std::max(f.sigma_beta_rad, sd_b), ref_.sigma_beta_rad);
    window_[i].z_alpha = za;
    window_[i].z_beta = zb;
    cusum_alpha_.add(za);
    cusum_beta_.add(zb);
  }
  status_.cusum_alpha = cusum_alpha_.statistic();
  status_.cusum_beta = cusum_beta_.statistic();
  const bool alarm = cusum_alpha_.alarm() || cusum_beta_.alarm();
  if (alarm && status_.state != MountState::shift_suspected) {
    // The blocks before the change describe the old mount: the estimate of the new one starts
    // at the maximum-likelihood change point for a mean shift from the committed angles,
    // argmax_c sum over angles of (sum_{i >= c} z_i)^2 / (K - c). (The CUSUM's own last zero
    // often lies before the change: its random walk was above zero already.)
    std::size_t best = 0;
    double best_score = -1.0;
    for (std::size_t c = 0; c < window_.size(); ++c) {
      double sa = 0.0, sb = 0.0;
      for (std::size_t i = c; i < window_.size(); ++i) {
        sa += window_[i].z_alpha;
        sb += window_[i].z_beta;
      }
      const double score = (sa * sa + sb * sb) / static_cast<double>(window_.size() - c);
      if (score > best_score) {
        best_score = score;
        best = c;
      }
    }
    for (std::size_t c = 0; c < best; ++c)
      window_.pop_front();
    update_window_estimates();
  }
  status_.state = alarm ? MountState::shift_suspected : MountState::consistent;
}

void MountMonitor::update_window_estimates() noexcept {
  PooledScatter all;
  Eigen::Vector3d down_sum = Eigen::Vector3d::Zero();
  std::vector<double> alphas, betas, tilt_alphas, tilt_betas;
  double turning = 0.0;
  for (const Block& b : window_) {
    all.merge(b.field);
    alphas.push_back(b.fit->misalignment.alpha_rad);
    betas.push_back(b.fit->misalignment.beta_rad);
    turning += b.turning_deg;
    if (b.down_count > 0) {
      down_sum += b.down_sum;
      const Misalignment t = misalignment_from_body_z(b.down_sum);
      tilt_alphas.push_back(t.alpha_rad);
      tilt_betas.push_back(t.beta_rad);
    }
  }
  status_.window_turning_deg = turning;
  const double k = static_cast<double>(window_.size());
  if (const auto fit = fit_plane(all)) {
    MountEstimate e;
    e.misalignment = fit->misalignment;
    e.blocks = window_.size();
    e.sigma_alpha_rad = std::max(fit->sigma_alpha_rad, robust_sd(alphas) / std::sqrt(k));
    e.sigma_beta_rad = std::max(fit->sigma_beta_rad, robust_sd(betas) / std::sqrt(k));
    status_.magnetic = e;
  }
  status_.tilt.reset();
  if (tilt_alphas.size() >= std::max<std::size_t>(2, s_.min_blocks)) {
    const double kt = static_cast<double>(tilt_alphas.size());
    MountEstimate e;
    e.misalignment = misalignment_from_body_z(down_sum);
    e.blocks = tilt_alphas.size();
    e.sigma_alpha_rad = robust_sd(tilt_alphas) / std::sqrt(kt);
    e.sigma_beta_rad = robust_sd(tilt_betas) / std::sqrt(kt);
    status_.tilt = e;
  }
  status_.estimates_disagree = false;
  if (status_.magnetic && status_.tilt && window_.size() >= s_.min_blocks) {
    const MountEstimate& m = *status_.magnetic;
    const MountEstimate& t = *status_.tilt;
    const double da = std::abs(m.misalignment.alpha_rad - t.misalignment.alpha_rad);
    const double db = std::abs(m.misalignment.beta_rad - t.misalignment.beta_rad);
    status_.estimates_disagree =
        da > s_.disagreement_sigmas * combined(m.sigma_alpha_rad, t.sigma_alpha_rad) ||
        db > s_.disagreement_sigmas * combined(m.sigma_beta_rad, t.sigma_beta_rad);
  }
}

}  // namespace cgw::calib
