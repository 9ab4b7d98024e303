// The calibration file format: the documented checksum, golden files written by an independent
// implementation (tests/data/gateway/make_golden.py), and one golden file per kind of damage.
#include "gateway/persistence/calibration_file_format.hpp"

#include <cstdio>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "gateway_test_support.hpp"

namespace cgw::gateway {
namespace {

using test::golden;
using test::golden_identity;
using test::read_file;
using test::sample_record;
using test::utc;

TEST(CalibrationFileFormat, Crc32IsTheIeeeCheckValue) {
  EXPECT_EQ(crc32_ieee("123456789"), 0xCBF43926u);  // the standard check value of CRC-32
  EXPECT_EQ(crc32_ieee(""), 0u);
}

TEST(CalibrationFileFormat, GoldenValidFileDecodesToItsValues) {
  const LoadResult r =
      decode_calibration(read_file(golden("calibration_valid_v1.json")), golden_identity());
  ASSERT_EQ(r.problem, LoadProblem::none) << r.detail;
  ASSERT_TRUE(r.record);
  EXPECT_FALSE(r.health_flag());
  const CalibrationRecord& c = *r.record;
  EXPECT_EQ(c.identity, golden_identity());
  EXPECT_EQ(c.committed_at, utc("2024-05-17T09:30:00Z"));
  EXPECT_EQ(c.method, calib::Method::plane);
  EXPECT_EQ(c.misalignment.alpha_rad, calib::deg_to_rad(1.25));
  EXPECT_EQ(c.misalignment.beta_rad, calib::deg_to_rad(-2.5));
  EXPECT_EQ(c.sigma_alpha_rad, calib::deg_to_rad(0.0125));
  EXPECT_EQ(c.sigma_beta_rad, calib::deg_to_rad(0.015625));
  EXPECT_EQ(c.quality, calib::Quality::poor);
  EXPECT_EQ(c.reasons, std::vector<calib::Reason>{calib::Reason::insufficient_coverage});
  EXPECT_EQ(c.samples, 288u);
  EXPECT_EQ(c.coverage_deg, 290.5);
  ASSERT_TRUE(c.in_plane_iron);
  EXPECT_EQ(c.in_plane_iron->hard_iron_body_xy, Eigen::Vector2d(3.5, -1.75));
  Eigen::Matrix2d soft;
  soft << 1.015625, 0.03125, 0.03125, 0.984375;
  EXPECT_EQ(c.in_plane_iron->soft_iron_correction, soft);
  EXPECT_EQ(c.in_plane_iron->semi_major, 20.5);
  EXPECT_EQ(c.in_plane_iron->semi_minor, 19.25);
  EXPECT_EQ(c.in_plane_iron->major_axis_angle_rad, calib::deg_to_rad(30.0));
  EXPECT_EQ(c.in_plane_iron->residual_rms, 0.125);
  EXPECT_EQ(c.in_plane_iron->refinement_iterations, 4);

  const LoadResult plain = decode_calibration(
      read_file(golden("calibration_valid_without_iron.json")), golden_identity());
  ASSERT_EQ(plain.problem, LoadProblem::none) << plain.detail;
  EXPECT_FALSE(plain.record->in_plane_iron);
  EXPECT_EQ(plain.record->quality, calib::Quality::good);
  EXPECT_TRUE(plain.record->reasons.empty());
  // Both were written before the integrity monitors: no swing geometry, nothing to monitor with.
  EXPECT_FALSE(c.swing);
  EXPECT_FALSE(integrity_reference(c));
}

TEST(CalibrationFileFormat, GoldenFileWithTheSwingGeometryDecodesIt) {
  const LoadResult r =
      decode_calibration(read_file(golden("calibration_valid_with_swing.json")), golden_identity());
  ASSERT_EQ(r.problem, LoadProblem::none) << r.detail;
  ASSERT_TRUE(r.record->swing);
  const SwingGeometry& g = *r.record->swing;
  EXPECT_EQ(g.circle_centre_sensor_uT, Eigen::Vector3d(0.75, -1.5, 42.25));
  EXPECT_EQ(g.radius_uT, 19.875);
  EXPECT_EQ(g.plane_offset_uT, 42.25);
  EXPECT_EQ(g.noise_sigma_uT, 0.0625);

  const auto ref = integrity_reference(*r.record);
  ASSERT_TRUE(ref);
  EXPECT_EQ(ref->misalignment, r.record->misalignment);
  EXPECT_EQ(ref->sigma_beta_rad, r.record->sigma_beta_rad);
  EXPECT_EQ(ref->radius, 19.875);
  EXPECT_EQ(ref->plane_offset, 42.25);
  EXPECT_EQ(ref->noise_sigma, 0.0625);
  EXPECT_EQ(ref->circle_centre_sensor, g.circle_centre_sensor_uT);
  EXPECT_EQ(r.record->source, CalibrationSource::swing) << "no \"source\": a swing";

  const LoadResult adopted = decode_calibration(
      read_file(golden("calibration_valid_from_monitor.json")), golden_identity());
  ASSERT_EQ(adopted.problem, LoadProblem::none) << adopted.detail;
  EXPECT_EQ(adopted.record->source, CalibrationSource::mount_monitor);
}

struct Damaged {
  const char* file;
  LoadProblem problem;
  const char* detail_mentions;
};

class DamagedGoldenFile : public ::testing::TestWithParam<Damaged> {};

TEST_P(DamagedGoldenFile, IsAValueWithAReasonNeverACrash) {
  const auto& p = GetParam();
  const std::string bytes = read_file(golden(p.file));
  ASSERT_TRUE(bytes.size() > 0 || std::string(p.file) == "calibration_empty.json") << p.file;
  const LoadResult r = decode_calibration(bytes, golden_identity());
  EXPECT_EQ(r.problem, p.problem) << to_string(r.problem) << ": " << r.detail;
  EXPECT_FALSE(r.record.has_value());
  EXPECT_TRUE(r.health_flag());
  EXPECT_THAT(r.detail, ::testing::HasSubstr(p.detail_mentions));
}

INSTANTIATE_TEST_SUITE_P(
    Files, DamagedGoldenFile,
    ::testing::Values(
        Damaged{"calibration_truncated.json", LoadProblem::not_json, "JSON"},
        Damaged{"calibration_empty.json", LoadProblem::not_json, "JSON"},
        Damaged{"calibration_bit_flipped.json", LoadProblem::bad_checksum, "crc32:8f7645d2"},
        Damaged{"calibration_wrong_checksum.json", LoadProblem::bad_checksum, "crc32:00000000"},
        Damaged{"calibration_other_sensor.json", LoadProblem::other_sensor, "B20K9876"},
        Damaged{"calibration_other_protocol.json", LoadProblem::other_sensor, "os5000"},
        Damaged{"calibration_future_version.json", LoadProblem::unsupported_version,
                "format_version 2"},
        Damaged{"calibration_rejected_quality.json", LoadProblem::invalid_content, "quality"},
        Damaged{"calibration_angle_out_of_range.json", LoadProblem::invalid_content, "alpha_deg"},
        Damaged{"calibration_missing_beta.json", LoadProblem::invalid_content, "beta_deg"},
        Damaged{"calibration_not_ours.json", LoadProblem::not_a_calibration_file, "format"},
        Damaged{"calibration_swing_without_radius.json", LoadProblem::invalid_content, "radius_uT"},
        Damaged{"calibration_json_array.json", LoadProblem::not_a_calibration_file, "format"}));

CalibrationRecord rich_record() {
  CalibrationRecord r = sample_record(3.25, -7.125);
  r.committed_at = utc("2025-01-02T03:04:05Z");
  r.quality = calib::Quality::poor;
  r.reasons = {calib::Reason::insufficient_coverage, calib::Reason::not_converged};
  r.method = calib::Method::paper;
  calib::InPlaneIron iron;
  iron.hard_iron_body_xy = {1.0 / 3.0, -2.0 / 7.0};
  iron.soft_iron_correction << 1.01, 0.02, 0.02, 0.99;
  iron.semi_major = 21.1;
  iron.semi_minor = 19.9;
  iron.major_axis_angle_rad = 0.3;
  iron.residual_rms = 0.05;
  iron.refinement_iterations = 3;
  r.in_plane_iron = iron;
  r.swing = SwingGeometry{.circle_centre_sensor_uT = {1.0 / 3.0, -0.1, 41.7},
                          .radius_uT = 20.0 / 3.0 * 3.0 + 0.1,
                          .plane_offset_uT = -41.7,
                          .noise_sigma_uT = 0.07};
  r.source = CalibrationSource::mount_monitor;
  return r;
}

TEST(CalibrationFileFormat, RoundTripKeepsEveryValue) {
  const CalibrationRecord r = rich_record();
  const LoadResult back = decode_calibration(encode_calibration(r), r.identity);
  ASSERT_EQ(back.problem, LoadProblem::none) << back.detail;
  const CalibrationRecord& b = *back.record;
  // Angles travel in degrees: equal up to the last bits of the degree/radian conversion.
  EXPECT_NEAR(b.misalignment.alpha_rad, r.misalignment.alpha_rad, 1e-15);
  EXPECT_NEAR(b.misalignment.beta_rad, r.misalignment.beta_rad, 1e-15);
  EXPECT_NEAR(b.sigma_alpha_rad, r.sigma_alpha_rad, 1e-17);
  EXPECT_NEAR(b.sigma_beta_rad, r.sigma_beta_rad, 1e-17);
  ASSERT_TRUE(b.in_plane_iron);
  EXPECT_NEAR(b.in_plane_iron->major_axis_angle_rad, 0.3, 1e-15);
  CalibrationRecord same = b;
  same.misalignment = r.misalignment;
  same.sigma_alpha_rad = r.sigma_alpha_rad;
  same.sigma_beta_rad = r.sigma_beta_rad;
  same.in_plane_iron->major_axis_angle_rad = r.in_plane_iron->major_axis_angle_rad;
  EXPECT_EQ(same, r);  // everything else exactly
}

TEST(CalibrationFileFormat, EncodedChecksumIsCrc32OfTheCanonicalPayload) {
  const CalibrationRecord r = rich_record();
  const auto doc = nlohmann::json::parse(encode_calibration(r));
  EXPECT_EQ(doc["format"], "compass-gateway-calibration");
  EXPECT_EQ(doc["format_version"], 1);
  char expected[16];
  std::snprintf(expected, sizeof expected, "crc32:%08x",
                crc32_ieee(doc["payload"].dump(-1, ' ', true)));
  EXPECT_EQ(doc["checksum"], expected);
  EXPECT_EQ(doc["payload"]["alpha_deg"], 3.25);
  EXPECT_EQ(doc["payload"]["committed_at"], "2025-01-02T03:04:05Z");
  EXPECT_EQ(doc["payload"]["reasons"][1], "not_converged");
}

TEST(CalibrationFileFormat, EveryTruncationOfAValidFileIsRejected) {
  const CalibrationRecord r = rich_record();
  const std::string text = encode_calibration(r);
  const std::size_t content_end = text.find_last_of('}') + 1;  // then only the newline
  for (std::size_t n = 0; n < content_end; ++n) {
    const LoadResult t = decode_calibration(text.substr(0, n), r.identity);
    EXPECT_NE(t.problem, LoadProblem::none) << "a prefix of " << n << " bytes was accepted";
  }
}

TEST(CalibrationFileFormat, NoSingleBitFlipChangesTheDecodedCalibration) {
  const CalibrationRecord r = rich_record();
  const std::string text = encode_calibration(r);
  const CalibrationRecord original = *decode_calibration(text, r.identity).record;
  int changed_but_accepted = 0;
  int rejected = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      std::string t = text;
      t[i] = static_cast<char>(t[i] ^ (1 << bit));
      const LoadResult d = decode_calibration(t, r.identity);
      // A flip in an insignificant byte (a blank that stays a blank, the case of an exponent)
      // may be accepted, but then it must decode to exactly the same calibration.
      if (!d.record) {
        ++rejected;
      } else if (!(*d.record == original)) {
        ++changed_but_accepted;
      }
    }
  }
  EXPECT_EQ(changed_but_accepted, 0);
  EXPECT_GT(rejected, static_cast<int>(text.size()) * 7);  // nearly every flip is caught
}

TEST(CalibrationFileFormat, LoadProblemNamesAreStable) {
  EXPECT_EQ(to_string(LoadProblem::bad_checksum), "bad_checksum");
  EXPECT_EQ(to_string(LoadProblem::other_sensor), "other_sensor");
  EXPECT_EQ(to_string(LoadProblem::unsupported_version), "unsupported_version");
  LoadResult missing;
  missing.problem = LoadProblem::missing;
  EXPECT_FALSE(missing.health_flag());  // a new installation is not a fault
}

}  // namespace
}  // namespace cgw::gateway
