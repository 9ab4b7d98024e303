// The durable store: round trip, keeping the previous calibration, revert semantics, a crash
// between write and rename (a stray temp file), damaged files and I/O errors as values.
#include "gateway/persistence/calibration_store.hpp"

#include <chrono>
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>

#include "gateway/persistence/atomic_file.hpp"
#include "gateway_test_support.hpp"

namespace cgw::gateway {
namespace {

namespace fs = std::filesystem;
using test::golden;
using test::golden_identity;
using test::read_file;
using test::sample_record;
using test::TempDir;
using test::utc;
using test::write_file;
using ::testing::HasSubstr;

CalibrationRecord stamped(CalibrationRecord r, SystemTime t) {
  r.committed_at = std::chrono::floor<std::chrono::seconds>(t);
  return r;
}

// Angles travel through degrees in the file; compare with the last-bit tolerance.
void expect_same(const CalibrationRecord& a, const CalibrationRecord& b) {
  EXPECT_NEAR(a.misalignment.alpha_rad, b.misalignment.alpha_rad, 1e-15);
  EXPECT_NEAR(a.misalignment.beta_rad, b.misalignment.beta_rad, 1e-15);
  EXPECT_EQ(a.identity, b.identity);
  EXPECT_EQ(a.committed_at, b.committed_at);
  EXPECT_EQ(a.quality, b.quality);
  EXPECT_EQ(a.samples, b.samples);
}

std::size_t count_temp_files(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().find(".tmp.") != std::string::npos) ++n;
  }
  return n;
}

const SystemTime kT1 = utc("2025-03-01T10:00:00Z") + std::chrono::milliseconds(750);
const SystemTime kT2 = utc("2025-03-02T11:30:15Z");

TEST(CalibrationStore, MissingFileMeansUncompensatedWithoutAFlag) {
  TempDir dir;
  CalibrationStore store(dir / "calibration.json");
  const LoadResult r = store.load(golden_identity());
  EXPECT_EQ(r.problem, LoadProblem::missing);
  EXPECT_FALSE(r.record);
  EXPECT_FALSE(r.health_flag());
  EXPECT_EQ(store.previous_file(), dir / "calibration.json.prev");
}

TEST(CalibrationStore, CommitThenLoadRoundTrips) {
  TempDir dir;
  CalibrationStore store(dir / "calibration.json");
  const CommitOutcome c = store.commit(sample_record(), kT1);
  ASSERT_TRUE(c.ok()) << c.error;
  EXPECT_FALSE(c.previous_available);                               // nothing was replaced
  EXPECT_EQ(c.written->committed_at, utc("2025-03-01T10:00:00Z"));  // whole seconds
  const LoadResult r = store.load(golden_identity());
  ASSERT_EQ(r.problem, LoadProblem::none) << r.detail;
  expect_same(*r.record, stamped(sample_record(), kT1));
  EXPECT_EQ(count_temp_files(dir.path()), 0u);
  struct stat st {};
  ASSERT_EQ(::stat((dir / "calibration.json").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
}

TEST(CalibrationStore, SecondCommitKeepsTheFirstAsPrevious) {
  TempDir dir;
  CalibrationStore store(dir / "calibration.json");
  ASSERT_TRUE(store.commit(sample_record(1.0, 2.0), kT1).ok());
  const CommitOutcome second = store.commit(sample_record(3.0, 4.0), kT2);
  ASSERT_TRUE(second.ok()) << second.error;
  EXPECT_TRUE(second.previous_available);
  expect_same(*store.load(golden_identity()).record, stamped(sample_record(3.0, 4.0), kT2));
  expect_same(*store.load_previous(golden_identity()).record,
              stamped(sample_record(1.0, 2.0), kT1));
}

TEST(CalibrationStore, RevertRestoresThePreviousOnceAndDurably) {
  TempDir dir;
  {
    CalibrationStore store(dir / "calibration.json");
    ASSERT_TRUE(store.commit(sample_record(1.0, 2.0), kT1).ok());
    ASSERT_TRUE(store.commit(sample_record(3.0, 4.0), kT2).ok());
    const RevertOutcome r = store.revert(golden_identity());
    ASSERT_TRUE(r.ok()) << r.error;
    EXPECT_FALSE(r.previous_available);
    expect_same(*r.restored, stamped(sample_record(1.0, 2.0), kT1));
  }
  // A new store on the same file (a restart) sees the restored calibration.
  CalibrationStore restarted(dir / "calibration.json");
  expect_same(*restarted.load(golden_identity()).record, stamped(sample_record(1.0, 2.0), kT1));
  EXPECT_EQ(restarted.load_previous(golden_identity()).problem, LoadProblem::missing);

  // Nothing left to revert to: refused, nothing changed.
  const std::string before = read_file(dir / "calibration.json");
  const RevertOutcome again = restarted.revert(golden_identity());
  EXPECT_FALSE(again.ok());
  EXPECT_THAT(again.error, HasSubstr("no usable previous calibration"));
  EXPECT_EQ(read_file(dir / "calibration.json"), before);
}

TEST(CalibrationStore, RevertRefusesAPreviousOfAnotherSensorAndChangesNothing) {
  TempDir dir;
  CalibrationStore store(dir / "calibration.json");
  ASSERT_TRUE(store.commit(sample_record(), kT1).ok());
  fs::copy_file(golden("calibration_other_sensor.json"), dir / "calibration.json.prev");
  const std::string current = read_file(dir / "calibration.json");
  const std::string previous = read_file(dir / "calibration.json.prev");
  const RevertOutcome r = store.revert(golden_identity());
  EXPECT_FALSE(r.ok());
  EXPECT_THAT(r.error, HasSubstr("other_sensor"));
  EXPECT_EQ(read_file(dir / "calibration.json"), current);
  EXPECT_EQ(read_file(dir / "calibration.json.prev"), previous);
}

TEST(CalibrationStore, CrashBetweenWriteAndRenameLeavesTheOldFileValid) {
  TempDir dir;
  CalibrationStore store(dir / "calibration.json");
  ASSERT_TRUE(store.commit(sample_record(1.0, 2.0), kT1).ok());
  // What a crash after write() and before rename() leaves: a temp file beside the target,
  // here with a complete new calibration and one cut short.
  CalibrationRecord next = stamped(sample_record(5.0, 6.0), kT2);
  write_file(dir / (temp_file_prefix(dir / "calibration.json") + "a1B2c3"),
             encode_calibration(next));
  write_file(dir / (temp_file_prefix(dir / "calibration.json") + "d4E5f6"),
             encode_calibration(next).substr(0, 100));
  const LoadResult r = store.load(golden_identity());
  ASSERT_EQ(r.problem, LoadProblem::none) << r.detail;
  expect_same(*r.record, stamped(sample_record(1.0, 2.0), kT1));

  // The next commit cleans the leftovers up and works normally.
  const CommitOutcome c = store.commit(sample_record(7.0, 8.0), kT2);
  ASSERT_TRUE(c.ok()) << c.error;
  EXPECT_EQ(c.stale_temp_files_removed, 2u);
  EXPECT_EQ(count_temp_files(dir.path()), 0u);
  expect_same(*store.load(golden_identity()).record, stamped(sample_record(7.0, 8.0), kT2));
}

class DamagedCurrentFile : public ::testing::TestWithParam<const char*> {};

TEST_P(DamagedCurrentFile, LoadsAsUncompensatedWithTheFlagAndIsNotKeptAsPrevious) {
  TempDir dir;
  CalibrationStore store(dir / "calibration.json");
  // An older valid calibration in .prev, a damaged current file.
  ASSERT_TRUE(store.commit(sample_record(1.0, 2.0), kT1).ok());
  ASSERT_TRUE(store.commit(sample_record(3.0, 4.0), kT1).ok());
  fs::copy_file(golden(GetParam()), dir / "calibration.json", fs::copy_options::overwrite_existing);
  const LoadResult r = store.load(golden_identity());
  EXPECT_FALSE(r.record);
  EXPECT_TRUE(r.health_flag());
  EXPECT_THAT(r.detail, HasSubstr((dir / "calibration.json").string()));
  EXPECT_THAT(r.detail, HasSubstr(std::string(to_string(r.problem))));

  // Committing over it works; the damaged file does not become the previous one.
  const CommitOutcome c = store.commit(sample_record(5.0, 6.0), kT2);
  ASSERT_TRUE(c.ok()) << c.error;
  EXPECT_TRUE(c.previous_available);
  expect_same(*store.load_previous(golden_identity()).record,
              stamped(sample_record(1.0, 2.0), kT1));
}

INSTANTIATE_TEST_SUITE_P(
    Golden, DamagedCurrentFile,
    ::testing::Values("calibration_truncated.json", "calibration_bit_flipped.json",
                      "calibration_wrong_checksum.json", "calibration_other_sensor.json",
                      "calibration_future_version.json", "calibration_empty.json"));

TEST(CalibrationStore, WriteErrorsAreValuesWithTheErrnoText) {
  TempDir dir;
  write_file(dir / "not-a-directory", "x");
  CalibrationStore store(dir / "not-a-directory" / "calibration.json");
  const CommitOutcome c = store.commit(sample_record(), kT1);
  EXPECT_FALSE(c.ok());
  EXPECT_THAT(c.error, HasSubstr("Not a directory"));
  EXPECT_THAT(c.error, HasSubstr("not-a-directory"));
  const LoadResult r = store.load(golden_identity());
  EXPECT_EQ(r.problem, LoadProblem::unreadable);
  EXPECT_TRUE(r.health_flag());
}

TEST(CalibrationStore, ADirectoryOrAHugeFileIsUnreadableNotACrash) {
  TempDir dir;
  fs::create_directory(dir / "calibration.json");
  EXPECT_EQ(CalibrationStore(dir / "calibration.json").load(golden_identity()).problem,
            LoadProblem::unreadable);
  write_file(dir / "huge.json", std::string(kMaxCalibrationFileBytes + 1, ' '));
  const LoadResult r = CalibrationStore(dir / "huge.json").load(golden_identity());
  EXPECT_EQ(r.problem, LoadProblem::unreadable);
  EXPECT_THAT(r.detail, HasSubstr("larger than"));
}

TEST(CalibrationStore, AFailedCommitLeavesTheCurrentFileUnchanged) {
  TempDir dir;
  CalibrationStore store(dir / "calibration.json");
  ASSERT_TRUE(store.commit(sample_record(1.0, 2.0), kT1).ok());
  const std::string before = read_file(dir / "calibration.json");
  // .prev cannot be written (a directory is in the way): the commit stops before touching the
  // current file.
  fs::create_directory(dir / "calibration.json.prev");
  const CommitOutcome c = store.commit(sample_record(3.0, 4.0), kT2);
  EXPECT_FALSE(c.ok());
  EXPECT_THAT(c.error, HasSubstr("keeping the previous calibration"));
  EXPECT_EQ(read_file(dir / "calibration.json"), before);
  EXPECT_EQ(count_temp_files(dir.path()), 0u);
}

}  // namespace
}  // namespace cgw::gateway
