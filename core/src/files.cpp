#include "vkservo/core/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <random>
#include <utility>

#include "vkservo/core/error.hpp"

namespace vkservo {
namespace {

constexpr std::string_view kTemporaryMark = ".vkservo-tmp-";

std::string reason(int error) { return std::strerror(error); }

// Closes on every path out, so an error never leaks the descriptor.
struct FileDescriptor {
  int fd = -1;
  ~FileDescriptor() {
    if (fd >= 0) ::close(fd);
  }
  int release() { return std::exchange(fd, -1); }
};

std::string temporary_name(const std::filesystem::path& path) {
  static std::atomic<uint64_t> counter{0};
  static const uint64_t salt = std::random_device{}();
  return "." + path.filename().string() + std::string(kTemporaryMark) + std::to_string(::getpid()) + "-" +
         std::to_string(salt % 1000000) + "-" + std::to_string(counter++);
}

}  // namespace

bool is_atomic_write_temporary(const std::string& name) {
  return !name.empty() && name[0] == '.' && name.find(kTemporaryMark) != std::string::npos;
}

void write_file_atomically(const std::filesystem::path& path, std::string_view bytes) {
  if (path.filename().empty()) throw InputError("cannot write '" + path.string() + "': it names no file");
  const std::filesystem::path directory = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  FileDescriptor file;
  std::filesystem::path temporary;
  for (int attempt = 0; file.fd < 0; ++attempt) {
    temporary = directory / temporary_name(path);
    file.fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (file.fd < 0 && (errno != EEXIST || attempt == 100))
      throw InputError("cannot write " + path.string() + ": " + reason(errno));
  }
  auto fail = [&](int error) {
    ::close(file.release());
    ::unlink(temporary.c_str());
    throw InputError("cannot write " + path.string() + ": " + reason(error) + " (nothing was changed there)");
  };
  for (size_t done = 0; done < bytes.size();) {
    const ssize_t wrote = ::write(file.fd, bytes.data() + done, bytes.size() - done);
    if (wrote < 0 && errno == EINTR) continue;
    if (wrote <= 0) fail(wrote < 0 ? errno : ENOSPC);
    done += static_cast<size_t>(wrote);
  }
  if (::close(file.release()) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    throw InputError("cannot write " + path.string() + ": " + reason(error) + " (nothing was changed there)");
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    throw InputError("cannot write " + path.string() + ": " + reason(error) + " (nothing was changed there)");
  }
}

std::filesystem::path create_private_directory_beside(const std::filesystem::path& path) {
  const std::filesystem::path directory = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::string pattern =
      (directory / ("." + path.filename().string() + std::string(kTemporaryMark) + "XXXXXX")).string();
  if (!::mkdtemp(pattern.data())) throw InputError("cannot write " + path.string() + ": " + reason(errno));
  return pattern;
}

RegularFile::RegularFile(const std::filesystem::path& path, uint64_t max_bytes, std::string_view what) {
  const std::string name = std::string(what) + " " + path.string();
  // Non-blocking, so a FIFO is refused below instead of waiting for a writer.
  FileDescriptor file;
  file.fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (file.fd < 0) throw InputError(name + ": " + reason(errno));
  struct stat info {};
  if (::fstat(file.fd, &info) != 0) throw InputError(name + ": " + reason(errno));
  if (!S_ISREG(info.st_mode))
    throw InputError(name + ": not a regular file (" +
                     (S_ISDIR(info.st_mode) ? "a directory" : "a FIFO, socket or device") + ")");
  if (static_cast<uint64_t>(info.st_size) > max_bytes)
    throw InputError(name + ": " + std::to_string(info.st_size) + " bytes, over the " +
                     std::to_string(max_bytes >> 20) + " MiB limit for a " + std::string(what));
  size_ = static_cast<uint64_t>(info.st_size);
  fd_ = file.release();
}

RegularFile::~RegularFile() {
  if (fd_ >= 0) ::close(fd_);
}

std::string read_regular_file(const std::filesystem::path& path, uint64_t max_bytes, std::string_view what) {
  const RegularFile file(path, max_bytes, what);
  std::string bytes(static_cast<size_t>(file.size()), '\0');
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t got = ::read(file.descriptor(), bytes.data() + done, bytes.size() - done);
    if (got < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (got < 0) throw InputError(std::string(what) + " " + path.string() + ": " + reason(errno));
    if (got == 0) break;  // shrank while read: take what is there
    done += static_cast<size_t>(got);
  }
  bytes.resize(done);
  return bytes;
}

void check_output_directory(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::exists(std::filesystem::symlink_status(path, error))) return;
  if (!std::filesystem::is_directory(std::filesystem::status(path, error)))
    throw InputError(path.string() + " exists and is not a directory; nothing was written");
  if (!std::filesystem::is_empty(path, error) || error)
    throw InputError(path.string() + " exists and is not empty; choose a new directory (nothing was overwritten)");
}

void create_output_directory(const std::filesystem::path& path) {
  check_output_directory(path);
  std::error_code error;
  std::filesystem::create_directories(path, error);
  if (error) throw InputError("cannot create " + path.string() + ": " + error.message());
}

}  // namespace vkservo
