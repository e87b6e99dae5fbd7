#pragma once
// Files in and out, so that no input hangs or exhausts vkservo and no output is ever
// left half-written: what every command and library part that touches a file uses.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace vkservo {

// The whole of `bytes` at `path`, or nothing there changed: written to a new, uniquely
// named file beside it (O_CREAT | O_EXCL | O_NOFOLLOW: never an existing file, never
// through a planted link), every write and the close checked (a full disk is an
// InputError naming the file), then renamed over `path`. A reader sees the old file or
// the new one, never part of one; an interrupted write leaves a hidden temporary only.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

// A new directory beside `path`, only the caller's (mode 0700, a unique name made with
// mkdtemp: never an existing one, so nothing planted in it), for a writer that must name
// its output file (a video writer) before putting it in place with a rename. InputError
// naming `path` when it cannot be made.
std::filesystem::path create_private_directory_beside(const std::filesystem::path& path);

// The bytes of a regular file, refused with an InputError naming `what` and the path when
// it is missing, not a regular file (a directory, a FIFO, a device: opened without
// blocking), or larger than `max_bytes`.
std::string read_regular_file(const std::filesystem::path& path, uint64_t max_bytes, std::string_view what);

// The same checks, the file left open for a reader that streams it instead of holding it
// whole (a model parsed straight from the file: a 230 MB model is not held twice).
class RegularFile {
 public:
  RegularFile(const std::filesystem::path& path, uint64_t max_bytes, std::string_view what);
  ~RegularFile();
  RegularFile(const RegularFile&) = delete;
  RegularFile& operator=(const RegularFile&) = delete;
  int descriptor() const { return fd_; }
  uint64_t size() const { return size_; }  // when opened

 private:
  int fd_ = -1;
  uint64_t size_ = 0;
};

// Refuses, before any work, an output directory that names a file or a directory that
// holds anything: nothing is ever overwritten. A new or empty one passes.
void check_output_directory(const std::filesystem::path& path);
// check_output_directory, then makes it (and its parents).
void create_output_directory(const std::filesystem::path& path);

// Whether `name` is one of write_file_atomically's temporaries (left by a killed writer).
bool is_atomic_write_temporary(const std::string& name);

}  // namespace vkservo
