#include "gateway/pipeline/sample_processor.hpp"

#include <cmath>

#include "calib/attitude.hpp"
#include "gateway/pipeline/sample_tilt.hpp"

namespace cgw::gateway {

SampleProcessor::SampleProcessor(HeadingSettings settings) noexcept
    : settings_(settings), compensator_(calib::CommittedCalibration{}) {}

void SampleProcessor::set_calibration(const std::optional<calib::CommittedCalibration>& cal,
                                      CompensationMethod method) noexcept {
  calibrated_ = cal.has_value();
  cal_ = cal.value_or(calib::CommittedCalibration{});
  cal_.small_angle = (method == CompensationMethod::small_angle);
  compensator_ = calib::Compensator(cal_);
  iron_compensator_.reset();
  if (calibrated_ && cal_.in_plane_iron && !cal_.iron_correction_enabled) {
    calib::CommittedCalibration with_iron = cal_;
    with_iron.iron_correction_enabled = true;
    iron_compensator_.emplace(with_iron);
  }
}

void SampleProcessor::set_declination(double declination_east_deg) noexcept {
  settings_.declination_east_deg = declination_east_deg;
}

void SampleProcessor::set_output_heading(CarrierOutputs& out, double heading_deg,
                                         serial::HeadingReference from) const noexcept {
  const bool want_true = settings_.reference == can::HeadingReference::true_north;
  const bool is_true = from == serial::HeadingReference::true_north;
  const can::HeadingReference source =
      is_true ? can::HeadingReference::true_north : can::HeadingReference::magnetic;
  // Converting needs a known declination; without one the heading keeps the reference it has
  // at the source, and says so (a true heading is never labelled magnetic, nor the reverse).
  if (want_true == is_true || !settings_.declination_east_deg) {
    out.heading_deg = calib::wrap_360(heading_deg);
    out.reference = source;
    return;
  }
  const double d = *settings_.declination_east_deg;
  out.heading_deg = calib::wrap_360(want_true ? heading_deg + d : heading_deg - d);
  out.reference = settings_.reference;
}

CarrierOutputs SampleProcessor::process(const serial::CompassSample& s) const noexcept {
  using serial::DeviceStatus;
  CarrierOutputs out;
  out.sample_time = s.arrival;
  out.sample_number = s.number;
  out.reference = settings_.reference;
  out.compensated = calibrated_;
  out.device_alarm = has(s.status, DeviceStatus::heading_alarm) ||
                     has(s.status, DeviceStatus::pitch_alarm) ||
                     has(s.status, DeviceStatus::roll_alarm);

  const bool pitch_ok = s.pitch_sensor_deg && !has(s.status, DeviceStatus::pitch_alarm);
  const bool roll_ok = s.roll_sensor_deg && !has(s.status, DeviceStatus::roll_alarm);

  if (const Eigen::Vector3d* field = usable_field(s)) {
    out.field_sensor_uT = *field;
    const calib::SensorTilt tilt = sample_tilt(s);
    const calib::CarrierField cf = compensator_.compensate(*field, tilt);
    out.field_body_uT = cf.field_body;
    set_output_heading(out, cf.heading_magnetic_deg, serial::HeadingReference::magnetic);
    out.level_assumed = !cf.tilt_compensated;
    if (iron_compensator_) {
      const double corrected =
          iron_compensator_->compensate(*field, tilt, false).heading_magnetic_deg;
      out.deviation_east_deg = std::remainder(corrected - cf.heading_magnetic_deg, 360.0);
    }
    if (cf.carrier_tilt) {
      out.pitch_deg = cf.carrier_tilt->pitch_deg;
      out.roll_deg = cf.carrier_tilt->roll_deg;
    }
    return out;
  }

  // Attitude input: the device computed its own heading (and maybe tilt) in its sensor frame.
  if (s.heading_sensor_deg && !has(s.status, DeviceStatus::heading_alarm)) {
    calib::AttitudeDeg sensor;
    sensor.heading_deg = *s.heading_sensor_deg;
    // NMEA HDG: the sensor heading plus the device's deviation is its magnetic heading.
    if (s.deviation_east_deg) sensor.heading_deg += *s.deviation_east_deg;
    sensor.pitch_deg = pitch_ok ? *s.pitch_sensor_deg : 0.0;
    sensor.roll_deg = roll_ok ? *s.roll_sensor_deg : 0.0;
    const calib::AttitudeDeg carrier = compensator_.carrier_attitude(sensor);
    set_output_heading(out, carrier.heading_deg, s.heading_reference);
    if (pitch_ok && roll_ok) {
      out.pitch_deg = carrier.pitch_deg;
      out.roll_deg = carrier.roll_deg;
    } else {
      out.level_assumed = true;
    }
    return out;
  }

  // Tilt only (e.g. an XDR sentence with just PITCH/ROLL).
  if (pitch_ok && roll_ok) {
    const calib::TiltDeg t = calib::carrier_tilt_from_sensor(
        cal_.misalignment, calib::TiltDeg{*s.pitch_sensor_deg, *s.roll_sensor_deg});
    out.pitch_deg = t.pitch_deg;
    out.roll_deg = t.roll_deg;
  }
  return out;
}

}  // namespace cgw::gateway
