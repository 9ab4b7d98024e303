#include "gateway/persistence/atomic_file.hpp"

#include <cerrno>
#include <fcntl.h>
#include <system_error>
#include <unistd.h>
#include <utility>
#include <vector>

#include <sys/stat.h>

namespace cgw::gateway {
namespace {

namespace fs = std::filesystem;

FileError error_of(const char* operation, const fs::path& path, int err) {
  return {err, std::string(operation) + " " + path.string() + ": " +
                   std::error_code(err, std::generic_category()).message()};
}

fs::path directory_of(const fs::path& path) {
  const fs::path dir = path.parent_path();
  return dir.empty() ? fs::path(".") : dir;
}

// Closes a descriptor on scope exit unless released.
class Fd {
 public:
  explicit Fd(int fd) noexcept : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const noexcept { return fd_; }
  // close(2) reporting its error (NFS and some file systems report write errors only here).
  int close() noexcept {
    const int rc = ::close(fd_);
    fd_ = -1;
    return rc;
  }

 private:
  int fd_;
};

std::optional<FileError> fsync_directory(const fs::path& dir) {
  Fd fd(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (fd.get() < 0) return error_of("open directory", dir, errno);
  if (::fsync(fd.get()) != 0) return error_of("fsync directory", dir, errno);
  return std::nullopt;
}

}  // namespace

FileRead read_small_file(const fs::path& path, std::size_t max_bytes) noexcept {
  FileRead out;
  Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY));
  if (fd.get() < 0) {
    if (errno == ENOENT) {
      out.status = FileRead::Status::missing;
    } else {
      out.error = error_of("open", path, errno);
    }
    return out;
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) {
    out.error = error_of("fstat", path, errno);
    return out;
  }
  if (!S_ISREG(st.st_mode)) {
    out.error = FileError{0, "read " + path.string() + ": not a regular file"};
    return out;
  }
  std::string bytes;
  std::vector<char> buf(4096);
  for (;;) {
    const ssize_t n = ::read(fd.get(), buf.data(), buf.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      out.error = error_of("read", path, errno);
      return out;
    }
    if (n == 0) break;
    bytes.append(buf.data(), static_cast<std::size_t>(n));
    if (bytes.size() > max_bytes) {
      out.error = FileError{
          EFBIG, "read " + path.string() + ": larger than " + std::to_string(max_bytes) + " bytes"};
      return out;
    }
  }
  out.status = FileRead::Status::ok;
  out.bytes = std::move(bytes);
  return out;
}

std::string temp_file_prefix(const fs::path& path) {
  return "." + path.filename().string() + ".tmp.";
}

std::optional<FileError> write_file_atomically(const fs::path& path,
                                               std::string_view bytes) noexcept {
  const fs::path dir = directory_of(path);
  std::string name = (dir / (temp_file_prefix(path) + "XXXXXX")).string();
  Fd fd(::mkostemp(name.data(), O_CLOEXEC));
  if (fd.get() < 0) return error_of("create temp file", fs::path(name), errno);
  const fs::path temp(name);
  auto fail = [&temp](const char* op, int err) {
    FileError e = error_of(op, temp, err);
    ::unlink(temp.c_str());
    return e;
  };
  if (::fchmod(fd.get(), 0644) != 0) return fail("fchmod", errno);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd.get(), bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail("write", errno);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd.get()) != 0) return fail("fsync", errno);
  if (fd.close() != 0) return fail("close", errno);
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    FileError e = error_of("rename", temp, err);
    e.message = "rename " + temp.string() + " to " + path.string() + ": " +
                std::error_code(err, std::generic_category()).message();
    ::unlink(temp.c_str());
    return e;
  }
  return fsync_directory(dir);
}

std::optional<FileError> rename_durably(const fs::path& from, const fs::path& to) noexcept {
  if (::rename(from.c_str(), to.c_str()) != 0) return error_of("rename", from, errno);
  return fsync_directory(directory_of(to));
}

std::size_t remove_stale_temp_files(const fs::path& path) noexcept {
  const std::string prefix = temp_file_prefix(path);
  std::size_t removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(directory_of(path), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) == 0 && ::unlink(it->path().c_str()) == 0) ++removed;
  }
  return removed;
}

}  // namespace cgw::gateway
