// The pure compensation stage of the pipeline: one CompassSample (sensor frame) plus the active
// calibration and the heading settings in, CarrierOutputs out. No clocks, no I/O.
//
// Field input (HMR3300 *M, XDR, CCD, OS5000): carrier-frame field m_b = M^T m_s (exact inverse,
// or the paper's small-angle Eq. 2 when configured), optional in-plane iron, and a heading that
// is tilt-compensated with the tilt in the same sample when there is one (else the carrier is
// assumed level, flagged in `level_assumed`).
// Attitude input (HMR3300 *H, HPR, HDG/HDT/HDM): carrier attitude = sensor attitude composed
// with the misalignment rotation (calib/attitude.hpp).
// Magnetic vs true: true = magnetic + declination (east positive), wrapped to [0, 360); the
// output's reference is the configured one only when the declination is known, otherwise the
// source's own (CarrierOutputs::reference says which).
#pragma once

#include <optional>

#include "calib/compensation.hpp"
#include "gateway/config/gateway_config.hpp"
#include "gateway/pipeline/carrier_outputs.hpp"
#include "gateway/serial/compass_sample.hpp"

namespace cgw::gateway {

struct HeadingSettings {
  can::HeadingReference reference = can::HeadingReference::magnetic;
  // Unset: not known. Magnetic <-> true conversion needs it; without it a heading keeps (and
  // is labelled with) the reference it has at the source.
  std::optional<double> declination_east_deg;
};

class SampleProcessor {
 public:
  // No calibration: outputs are the sensor's values, `compensated` false.
  explicit SampleProcessor(HeadingSettings settings) noexcept;

  // Replaces the active calibration at once (commit, revert, start-up load); nullopt = none.
  void set_calibration(const std::optional<calib::CommittedCalibration>& cal,
                       CompensationMethod method) noexcept;
  void set_declination(double declination_east_deg) noexcept;
  const HeadingSettings& settings() const noexcept { return settings_; }
  bool calibrated() const noexcept { return calibrated_; }

  CarrierOutputs process(const serial::CompassSample& s) const noexcept;

 private:
  // Sets out.heading_deg and out.reference from a heading measured against `from`.
  void set_output_heading(CarrierOutputs& out, double heading_deg,
                          serial::HeadingReference from) const noexcept;

  HeadingSettings settings_;
  calib::CommittedCalibration cal_{};
  calib::Compensator compensator_;
  // With the committed in-plane iron applied, when it exists but the output does not apply it:
  // the difference of the two headings is the deviation the gateway knows (NMEA 2000 127250).
  std::optional<calib::Compensator> iron_compensator_;
  bool calibrated_ = false;
};

}  // namespace cgw::gateway
