// One writer per output folder, across processes and machines: `gnclab run` and `compare` hold
// the lock of the folder they write, so a second writer into it gets a clear error instead of
// mixing its runs with the first's.
//
// A lock file (`.gnclab.lock` in the folder) rather than flock(2), which network file systems
// (NFS, Lustre) do not reliably honour: it is created exclusively, names its holder (host, pid),
// and is refreshed (its mtime touched) every `refresh` while the holder lives. Another writer
// takes over a lock only when it is stale: its holder is a process of this host that no longer
// exists, or the file has not been refreshed for `stale_after` (a holder on another machine
// that died). Time on the file server is compared with time on the file server (a probe file's
// mtime), so clocks that disagree between machines do not matter.
#pragma once

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>

namespace gnc {

class FolderLock {
 public:
  static constexpr std::chrono::seconds refresh{10};
  static constexpr std::chrono::seconds stale_after{60};

  // Takes the lock of `folder` (which must exist). Throws gnc::Error naming the folder and the
  // holder when another live writer holds it, or when the lock file cannot be written.
  explicit FolderLock(const std::filesystem::path& folder);
  ~FolderLock();  // releases it (removes the file while it is still this holder's)
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  const std::filesystem::path& file() const { return file_; }

 private:
  void keep_fresh();

  std::filesystem::path file_;
  std::string holder_;  // the lock file's content: "gnclab <host> <pid>\n"
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread refresher_;
};

}  // namespace gnc
