// The durable calibration: one file (path configurable, default in the service's state
// directory) holding the committed calibration, and `<file>.prev` holding the one it replaced,
// for RevertCalibration. Format: gateway/persistence/calibration_file_format.hpp.
//
// Every write is atomic and durable (gateway/persistence/atomic_file.hpp), so a crash or power cut
// at any instant leaves a valid current file (old or new). Outcomes are values: a missing file
// means "start uncompensated"; a damaged file or one from another compass means "start
// uncompensated, log the detail and flag it in GatewayHealth"; I/O errors carry the errno text.
// Nothing here throws or crashes on any file content.
//
// Blocking file I/O with fsync: the daemon calls commit() and revert() off its I/O thread or
// accepts a few milliseconds of blocking (they run only on a user's command).
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

#include "gateway/calibration/calibration_record.hpp"
#include "gateway/persistence/calibration_file_format.hpp"

namespace cgw::gateway {

// Larger files are not calibration files (a v1 file is about 1 kB).
inline constexpr std::size_t kMaxCalibrationFileBytes = 64 * 1024;

struct CommitOutcome {
  std::optional<CalibrationRecord> written;  // as written (committed_at stamped); empty on error
  std::string error;                         // operation, path and errno text
  bool previous_available = false;           // a valid <file>.prev exists afterwards
  std::size_t stale_temp_files_removed = 0;  // leftovers of interrupted writes, cleaned up

  bool ok() const noexcept { return written.has_value(); }
};

struct RevertOutcome {
  std::optional<CalibrationRecord> restored;  // the calibration now current; empty on error
  std::string error;                          // why nothing was changed
  bool previous_available = false;            // always false after a successful revert

  bool ok() const noexcept { return restored.has_value(); }
};

class CalibrationStore {
 public:
  explicit CalibrationStore(std::filesystem::path file);

  const std::filesystem::path& file() const noexcept { return file_; }
  const std::filesystem::path& previous_file() const noexcept { return previous_; }

  // The current calibration for the compass `expected`.
  LoadResult load(const SensorIdentity& expected) const noexcept;
  // The previous one (what revert() would restore).
  LoadResult load_previous(const SensorIdentity& expected) const noexcept;

  // Makes `record` the current calibration, stamped with `now` (UTC, whole seconds). A valid
  // current calibration of the same compass becomes <file>.prev; an unusable one is not kept
  // (the existing .prev stays). On error the current file is unchanged.
  CommitOutcome commit(CalibrationRecord record, SystemTime now) noexcept;

  // Makes <file>.prev the current calibration again (the replaced one is discarded, so a
  // second revert has nothing to restore). Refused, changing nothing, when <file>.prev is
  // missing or unusable for `expected`.
  RevertOutcome revert(const SensorIdentity& expected) noexcept;

 private:
  LoadResult load_file(const std::filesystem::path& path, const SensorIdentity& expected,
                       std::string* raw) const noexcept;

  std::filesystem::path file_;
  std::filesystem::path previous_;
};

}  // namespace cgw::gateway
