// Test helper: compass-sim's physics (tools/compass-sim) driven in-process, sample by sample, for
// the integrity monitors of issue 15: a level calibration swing gives the committed reference,
// then a script (drive, remount, disturb) is played at the output rate and every reading is
// handed to a callback with its truth. No pty, no clock: the simulated time is the loop's.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "calib/calibration_reference.hpp"
#include "calib/calibration_sample.hpp"
#include "calib/compensation.hpp"
#include "calib/estimate.hpp"
#include "calib/units.hpp"
#include "tools/compass-sim/motion_script.hpp"
#include "tools/compass-sim/sensor_model.hpp"

namespace cgw::calib::test {

struct DriveSetup {
  double alpha_deg = 1.0;  // the mounting at the calibration
  double beta_deg = -0.5;
  double field_noise_uT = 0.3;
  double angle_noise_deg = 0.1;
  double rate_hz = 8.0;
  std::uint64_t seed = 1;
  sim::EarthField field{20.0, 45.0, 0.0};
};

inline sim::SensorModel make_model(const DriveSetup& d) {
  sim::Mounting m;
  m.tilt = {deg_to_rad(d.alpha_deg), deg_to_rad(d.beta_deg)};
  sim::SensorErrors e;
  e.field_noise_uT = d.field_noise_uT;
  e.angle_noise_deg = d.angle_noise_deg;
  e.hard_iron_uT = Eigen::Vector3d(3.0, -2.0, 1.5);
  return sim::SensorModel(d.field, m, e, d.seed);
}

inline SensorTilt tilt_of(const sim::DeviceReading& r) {
  SensorTilt t;
  t.accel_sensor = r.accel_sensor_g;
  return t;
}

// The committed calibration: a level 360-degree swing in 36 s, estimated by calib::estimate.
inline CalibrationReference calibrate(sim::SensorModel& model, double rate_hz) {
  const sim::MotionScript swing = sim::MotionScript::parse("rotate 360 36");
  std::vector<CalibrationSample> samples;
  for (double t = 0.0; t < swing.duration_s(); t += 1.0 / rate_hz) {
    CalibrationSample s;
    s.field_sensor = model.read(model.truth(swing.at(t))).field_sensor_uT;
    samples.push_back(s);
  }
  return calibration_reference(estimate(samples));
}

// Plays `script` at rate_hz; f(t_s, truth, reading) per sample.
template <typename F>
void play(const sim::MotionScript& script, sim::SensorModel& model, double rate_hz, F f) {
  const sim::MountChange* applied = nullptr;
  const auto n = static_cast<std::uint64_t>(script.duration_s() * rate_hz);
  for (std::uint64_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / rate_hz;
    if (const sim::MountChange* m = script.mount_at(t); m != nullptr && m != applied) {
      model.set_tilt_misalignment({deg_to_rad(m->alpha_deg), deg_to_rad(m->beta_deg)});
      applied = m;
    }
    const sim::TruthState truth = model.truth(script.at(t), script.disturbance_nav_uT(t));
    const sim::DeviceReading reading = model.read(truth);
    f(t, truth, reading);
  }
}

}  // namespace cgw::calib::test
