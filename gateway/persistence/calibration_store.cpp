#include "gateway/persistence/calibration_store.hpp"

#include <chrono>
#include <utility>

#include "gateway/persistence/atomic_file.hpp"

namespace cgw::gateway {

CalibrationStore::CalibrationStore(std::filesystem::path file)
    : file_(std::move(file)), previous_(file_.string() + ".prev") {}

LoadResult CalibrationStore::load_file(const std::filesystem::path& path,
                                       const SensorIdentity& expected,
                                       std::string* raw) const noexcept {
  FileRead read = read_small_file(path, kMaxCalibrationFileBytes);
  LoadResult result;
  switch (read.status) {
    case FileRead::Status::missing:
      result.problem = LoadProblem::missing;
      result.detail = path.string() + ": no such file";
      return result;
    case FileRead::Status::failed:
      result.problem = LoadProblem::unreadable;
      result.detail = read.error ? read.error->message : path.string() + ": unreadable";
      return result;
    case FileRead::Status::ok:
      break;
  }
  result = decode_calibration(read.bytes, expected);
  if (result.problem != LoadProblem::none) {
    result.detail =
        path.string() + ": " + std::string(to_string(result.problem)) + ": " + result.detail;
  } else if (raw != nullptr) {
    *raw = std::move(read.bytes);
  }
  return result;
}

LoadResult CalibrationStore::load(const SensorIdentity& expected) const noexcept {
  return load_file(file_, expected, nullptr);
}

LoadResult CalibrationStore::load_previous(const SensorIdentity& expected) const noexcept {
  return load_file(previous_, expected, nullptr);
}

CommitOutcome CalibrationStore::commit(CalibrationRecord record, SystemTime now) noexcept {
  CommitOutcome out;
  out.stale_temp_files_removed =
      remove_stale_temp_files(file_) + remove_stale_temp_files(previous_);
  record.committed_at = std::chrono::floor<std::chrono::seconds>(now);

  std::string current_bytes;
  const LoadResult current = load_file(file_, record.identity, &current_bytes);
  if (current.record) {
    if (auto err = write_file_atomically(previous_, current_bytes)) {
      out.error = "keeping the previous calibration: " + err->message;
      out.previous_available = load_previous(record.identity).record.has_value();
      return out;
    }
  }
  if (auto err = write_file_atomically(file_, encode_calibration(record))) {
    out.error = err->message;
  } else {
    out.written = std::move(record);
  }
  out.previous_available =
      load_previous(out.written ? out.written->identity : record.identity).record.has_value();
  return out;
}

RevertOutcome CalibrationStore::revert(const SensorIdentity& expected) noexcept {
  RevertOutcome out;
  LoadResult previous = load_previous(expected);
  if (!previous.record) {
    out.error = "no usable previous calibration: " + previous.detail;
    out.previous_available = false;
    return out;
  }
  if (auto err = rename_durably(previous_, file_)) {
    out.error = err->message;
    out.previous_available = true;
    return out;
  }
  out.restored = std::move(previous.record);
  out.previous_available = false;
  return out;
}

}  // namespace cgw::gateway
