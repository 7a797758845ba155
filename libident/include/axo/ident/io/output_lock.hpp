// One run per output: a command holds an advisory lock (flock(2)) on OUTPUT.lock, beside the
// output it writes, for its whole run, and a second run on the same output is refused at once,
// naming the holder (its process id and command line, which the holder writes into the lock
// file). The lock file is removed when the run ends, whichever way it ends; when a process dies,
// the kernel releases its lock and the next run takes the stale file over.
//
// Used by axo-fit-motor (--out), axo-fit-muscle (--out and the checkpoint) and axo-validate (the
// report folder). Advisory: it keeps our own tools apart, not other programs.
#pragma once

#include <string>

namespace axo::ident {

class OutputLock {
 public:
  /// Takes the lock of `output`. Throws InputError naming `option`, the output and the holder
  /// when another run holds it, or when the lock file cannot be created.
  OutputLock(const std::string& option, const std::string& output);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  /// The lock file: OUTPUT.lock.
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_{-1};
};

}  // namespace axo::ident
