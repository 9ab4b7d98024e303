#include "gateway/persistence/atomic_file.hpp"

#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gateway_test_support.hpp"

namespace cgw::gateway {
namespace {

namespace fs = std::filesystem;
using test::read_file;
using test::TempDir;
using test::write_file;

TEST(AtomicFile, WritesAndReplaces) {
  TempDir dir;
  const fs::path f = dir / "state";
  ASSERT_FALSE(write_file_atomically(f, "first").has_value());
  EXPECT_EQ(read_file(f), "first");
  ASSERT_FALSE(write_file_atomically(f, "second, longer").has_value());
  EXPECT_EQ(read_file(f), "second, longer");
  ASSERT_FALSE(write_file_atomically(f, "").has_value());
  EXPECT_EQ(read_file(f), "");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator{}), 1);
}

TEST(AtomicFile, AFailedRenameLeavesNoTempFileAndNamesTheError) {
  TempDir dir;
  fs::create_directory(dir / "target");
  write_file(dir / "target" / "inside", "x");  // a non-empty directory cannot be replaced
  const auto err = write_file_atomically(dir / "target", "data");
  ASSERT_TRUE(err.has_value());
  EXPECT_THAT(err->message, ::testing::HasSubstr("rename"));
  EXPECT_NE(err->error_number, 0);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator{}), 1);
}

TEST(AtomicFile, ReadDistinguishesMissingFromFailed) {
  TempDir dir;
  EXPECT_EQ(read_small_file(dir / "absent", 10).status, FileRead::Status::missing);
  write_file(dir / "small", "12345");
  const FileRead ok = read_small_file(dir / "small", 5);
  EXPECT_EQ(ok.status, FileRead::Status::ok);
  EXPECT_EQ(ok.bytes, "12345");
  const FileRead big = read_small_file(dir / "small", 4);
  EXPECT_EQ(big.status, FileRead::Status::failed);
  ASSERT_TRUE(big.error);
  EXPECT_THAT(big.error->message, ::testing::HasSubstr("larger than 4 bytes"));
}

TEST(AtomicFile, StaleTempFilesAreRemovedOnlyForTheirTarget) {
  TempDir dir;
  const fs::path f = dir / "calibration.json";
  write_file(dir / (temp_file_prefix(f) + "abc123"), "partial");
  write_file(dir / ".other.json.tmp.abc123", "not ours");
  EXPECT_EQ(remove_stale_temp_files(f), 1u);
  EXPECT_TRUE(fs::exists(dir / ".other.json.tmp.abc123"));
  EXPECT_EQ(temp_file_prefix(f), ".calibration.json.tmp.");
}

}  // namespace
}  // namespace cgw::gateway
