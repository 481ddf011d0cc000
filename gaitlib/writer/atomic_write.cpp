#include "atomic_write.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>

namespace cosmos {
namespace {

std::string failed(const std::string& what, const std::string& file) {
  return what + " " + file + ": " + std::strerror(errno);
}

// fsync and close of fd (tmp's); "" or the first step that failed.
std::string sync_close(int fd, const std::string& tmp) {
  std::string err;
  if (::fsync(fd) != 0) err = failed("cannot fsync", tmp);
  if (::close(fd) != 0 && err.empty()) err = failed("cannot close", tmp);
  return err;
}

// The rename of a synced tmp to path, then the folder's fsync. err is what went wrong
// before: if not "", tmp is removed and err returned, as on a failed rename.
std::string rename_synced(std::string err, const std::string& tmp, const std::string& path) {
  if (err.empty() && ::rename(tmp.c_str(), path.c_str()) != 0)
    err = failed("cannot rename " + tmp + " to", path);
  if (!err.empty()) {
    ::unlink(tmp.c_str());
    return err;
  }
  // The rename itself is durable only once the folder is synced.
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) return failed("cannot open folder", dir);
  if (::fsync(dfd) != 0) err = failed("cannot fsync folder", dir);
  if (::close(dfd) != 0 && err.empty()) err = failed("cannot close folder", dir);
  return err;
}

}  // namespace

std::string write_file_atomic(const std::string& path, const std::string& content) {
  // Same folder (rename does not cross file systems); the pid keeps two writers apart.
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return failed("cannot create", tmp);
  std::string err;
  for (size_t done = 0; err.empty() && done < content.size();) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) err = failed("cannot write", tmp);
    else done += static_cast<size_t>(n);
  }
  if (err.empty()) {
    err = sync_close(fd, tmp);
  } else {
    ::close(fd);
  }
  return rename_synced(err, tmp, path);
}

std::string commit_file_atomic(const std::string& tmp, const std::string& path) {
  // fsync needs an open descriptor; a read-only one flushes what the writer left.
  const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    std::string err = failed("cannot open", tmp);
    ::unlink(tmp.c_str());
    return err;
  }
  return rename_synced(sync_close(fd, tmp), tmp, path);
}

}  // namespace cosmos
