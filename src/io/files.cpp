#include "stripes/io/files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "stripes/io/error.hpp"
#include "stripes/io/signals.hpp"

namespace stripes::io {
namespace {

std::string reason() { return std::strerror(errno); }

std::string folder_of(const std::string& path) {
  const std::string d = std::filesystem::path(path).parent_path().string();
  return d.empty() ? "." : d;
}

// "pid N on HOST" from a lock file's content ("" when it holds none).
std::string holder(int fd) {
  char buf[256] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return "";
  long pid = 0;
  char host[200] = {};
  if (std::sscanf(buf, "%ld %199s", &pid, host) < 1) return "";
  return "pid " + std::to_string(pid) + (host[0] ? std::string(" on ") + host : std::string());
}

}  // namespace

std::string temporary_name(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  const std::filesystem::path p(path);
  const std::string name = "." + p.filename().string() + "." + std::to_string(::getpid()) + "." +
                           std::to_string(counter++) + ".tmp";
  return (p.parent_path() / name).string();
}

void commit_file(const std::string& tmp, const std::string& path) {
  const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const std::string why = reason();
    if (fd >= 0) ::close(fd);
    throw InternalError("cannot write '" + path + "' to disk (" + why + ")");
  }
  ::close(fd);
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw InternalError("cannot rename '" + tmp + "' to '" + path + "' (" + reason() + ")");
  // the new name itself is durable only once the folder is (some file systems cannot sync one)
  const int dir = ::open(folder_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    if (::fsync(dir) != 0 && errno != EINVAL && errno != EROFS) {
      const std::string why = reason();
      ::close(dir);
      throw InternalError("cannot write the folder of '" + path + "' to disk (" + why + ")");
    }
    ::close(dir);
  }
}

OutputLock::OutputLock(const std::string& output) : path_(output + ".lock") {
  for (int attempt = 0; attempt < 8; ++attempt) {
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      throw InputError("option -output: value '" + output + "': cannot create its lock file '" + path_ + "' (" +
                       reason() + ")");
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const std::string who = holder(fd);
      ::close(fd);
      throw InputError("output '" + output + "' is in use by another stripes run (" +
                       (who.empty() ? std::string("starting") : who) + "; lock file '" + path_ +
                       "'): wait for it to end or choose another -output");
    }
    // The holder removes the file before it lets go: a lock on a file no longer under the name
    // is no lock, try again.
    struct stat a {}, b {};
    if (::fstat(fd, &a) != 0 || ::stat(path_.c_str(), &b) != 0 || a.st_ino != b.st_ino || a.st_dev != b.st_dev) {
      ::close(fd);
      continue;
    }
    const std::string stale = holder(fd);
    if (!stale.empty())
      std::fprintf(stderr, "stripes: note: took over the lock file '%s' of %s, which has ended\n", path_.c_str(),
                   stale.c_str());
    char host[128] = {};
    ::gethostname(host, sizeof host - 1);
    const std::string me = std::to_string(::getpid()) + " " + (host[0] ? host : "?") + "\n";
    if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size())) {
      const std::string why = reason();
      ::unlink(path_.c_str());
      ::close(fd);
      throw InternalError("cannot write the lock file '" + path_ + "' (" + why + ")");
    }
    fd_ = fd;
    handle_ = remove_on_signal(path_);
    return;
  }
  throw InternalError("cannot take the lock file '" + path_ + "': it keeps changing");
}

OutputLock::~OutputLock() {
  forget_on_signal(handle_);
  if (fd_ >= 0) {
    ::unlink(path_.c_str());  // before the lock is let go (see the constructor)
    ::close(fd_);
  }
}

}  // namespace stripes::io
