// Writing files so that a failure is never silent: every write, flush, sync and close is checked,
// and a failure throws FileError naming the file and the system's reason (strerror), e.g.
// "cannot write runs/x/actor.json: No space left on device". Standard library and POSIX only.
#pragma once

#include <string>
#include <string_view>
#include <stdexcept>

namespace ipas::util {

class FileError : public std::runtime_error {
 public:
  // "cannot <what> <path>: <strerror(error)>"
  FileError(const std::string& what, const std::string& path, int error);
  const std::string& path() const { return path_; }
  int error() const { return error_; }  // errno

 private:
  std::string path_;
  int error_;
};

enum class Sync {
  kNone,     // survives the death of the process (the kernel has the bytes)
  kDurable,  // also survives the death of the host: the data is on the disk (fsync/fdatasync)
};

// Writes `contents` to a temporary file beside `path` (path + ".tmp", same directory, so the
// rename is atomic) and renames it to `path` once every byte is written and the file closed:
// `path` is then either what it was before or the whole of `contents`, never a part. kDurable:
// the file is fsync'ed before the rename and its directory after it. On failure the temporary
// file is removed, `path` is left as it was, and FileError is thrown.
void WriteFileAtomically(const std::string& path, std::string_view contents,
                         Sync sync = Sync::kNone);

// fsync of a directory: makes a file created, renamed or removed in it durable. Throws FileError.
void SyncDirectory(const std::string& dir);

// The directory part of a path ("." when it has none).
std::string DirectoryOf(const std::string& path);

// A file written by appending, each Append checked; with kDurable each Append returns once its
// bytes are on the disk (fdatasync), and creating the file syncs its directory.
class AppendFile {
 public:
  // Opens (creating it when absent) `path` for appending. Throws FileError.
  AppendFile(const std::string& path, Sync sync);
  ~AppendFile();
  AppendFile(AppendFile&& other) noexcept;
  AppendFile& operator=(AppendFile&& other) noexcept;
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  // Writes all of `bytes` at the end of the file (then syncs, kDurable). Throws FileError; the
  // file may then end in a part of `bytes`.
  void Append(std::string_view bytes);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  Sync sync_ = Sync::kNone;
  int fd_ = -1;
};

// Cuts `path` to `size` bytes (and, kDurable, syncs it). Throws FileError.
void TruncateFile(const std::string& path, long long size, Sync sync);

}  // namespace ipas::util
