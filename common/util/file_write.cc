#include "util/file_write.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

namespace ipas::util {

namespace {

// write(2) until every byte is out: 0, or the errno of the failing call.
int WriteAll(int fd, std::string_view bytes) {
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return 0;
}

int SyncFd(int fd, bool data_only) {
  for (;;) {
    const int r = data_only ? ::fdatasync(fd) : ::fsync(fd);
    if (r == 0) return 0;
    if (errno != EINTR) return errno;
  }
}

}  // namespace

FileError::FileError(const std::string& what, const std::string& path, int error)
    : std::runtime_error("cannot " + what + " " + path + ": " + std::strerror(error)),
      path_(path),
      error_(error) {}

std::string DirectoryOf(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

void SyncDirectory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw FileError("open the directory", dir, errno);
  const int err = SyncFd(fd, false);
  ::close(fd);
  if (err != 0) throw FileError("sync the directory", dir, err);
}

void WriteFileAtomically(const std::string& path, std::string_view contents, Sync sync) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw FileError("write", path, errno);
  int err = WriteAll(fd, contents);
  if (err == 0 && sync == Sync::kDurable) err = SyncFd(fd, false);
  // close() reports what a delayed write-back could not do (NFS, quotas).
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) {
    ::unlink(tmp.c_str());
    throw FileError("write", path, err);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    err = errno;
    ::unlink(tmp.c_str());
    throw FileError("rename " + tmp + " to", path, err);
  }
  if (sync == Sync::kDurable) SyncDirectory(DirectoryOf(path));
}

AppendFile::AppendFile(const std::string& path, Sync sync) : path_(path), sync_(sync) {
  struct stat st {};
  const bool existed = ::stat(path.c_str(), &st) == 0;
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw FileError("open for appending", path, errno);
  if (!existed && sync == Sync::kDurable) {
    const int err = SyncFd(fd_, false);
    if (err != 0) {
      ::close(fd_);
      fd_ = -1;
      throw FileError("sync", path, err);
    }
    SyncDirectory(DirectoryOf(path));
  }
}

AppendFile::~AppendFile() {
  if (fd_ >= 0) ::close(fd_);
}

AppendFile::AppendFile(AppendFile&& other) noexcept
    : path_(std::move(other.path_)), sync_(other.sync_), fd_(std::exchange(other.fd_, -1)) {}

AppendFile& AppendFile::operator=(AppendFile&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(other.path_);
    sync_ = other.sync_;
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

void AppendFile::Append(std::string_view bytes) {
  int err = WriteAll(fd_, bytes);
  // fdatasync: the data and the file's new size, not its times (cheaper than fsync).
  if (err == 0 && sync_ == Sync::kDurable) err = SyncFd(fd_, true);
  if (err != 0) throw FileError("append to", path_, err);
}

void TruncateFile(const std::string& path, long long size, Sync sync) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) throw FileError("open", path, errno);
  int err = ::ftruncate(fd, static_cast<off_t>(size)) == 0 ? 0 : errno;
  if (err == 0 && sync == Sync::kDurable) err = SyncFd(fd, false);
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) throw FileError("truncate", path, err);
}

}  // namespace ipas::util
