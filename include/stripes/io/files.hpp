#pragma once
// Output files that are safe against a second run, a crash and a power cut: a lock per output, a
// temporary name no other run uses, and a commit that makes the file durable before it appears.
#include <string>

namespace stripes::io {

// "<dir>/.<name>.<pid>.<n>.tmp": unique per process and call, in the folder of `path` (so that the
// rename is atomic), hidden from globs of the results. Removed if a signal ends the process.
std::string temporary_name(const std::string& path);

// fsync(tmp), rename(tmp, path), fsync(folder): after it returns the file is on disk under its
// final name. Throws io::InternalError when the disk refuses.
void commit_file(const std::string& tmp, const std::string& path);

// "<output>.lock" held (flock) for the lifetime of the object, holding "<pid> <host>". A second
// run on the same output is refused at once (io::InputError naming the holder); a lock left by a
// process that is gone (killed, power cut) is taken over with a note on stderr. The lock file is
// removed at exit, also when a signal ends the process.
class OutputLock {
 public:
  explicit OutputLock(const std::string& output);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1, handle_ = -1;
};

}  // namespace stripes::io
