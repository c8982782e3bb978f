// Claims that let several processes, on one machine or many, render one shot
// into one shared folder: before rendering frame N a process creates
// DIR/.frame_NNNN.claim exclusively, holding "host pid unix-time" (written to
// a private file, ".frame_NNNN.claim.tmp.HOST.PID", then hard-linked to the
// claim's name: link() is atomic and fails when the name exists, on local
// filesystems and on NFS). A claim whose process is gone (same host, no such
// pid) or that is older than a limit is stale and is taken over, with the dead
// process' temporary files; private files of dead processes that never became
// a claim are removed by the next process to claim the frame.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace finray::app {

class FrameClaim {
 public:
  // The claim on `frame` in `dir`, or nothing when a live process holds it.
  // Throws std::runtime_error when the folder is not writable.
  static std::optional<FrameClaim> acquire(const std::filesystem::path& dir, int frame, double stale_after_s);

  FrameClaim(FrameClaim&& other) noexcept;
  FrameClaim& operator=(FrameClaim&&) = delete;
  ~FrameClaim();  // releases: removes the claim file

 private:
  explicit FrameClaim(std::filesystem::path path) : path_(std::move(path)) {}
  std::filesystem::path path_;
};

// "host pid unix-time" of this process, now.
std::string claim_stamp();

}  // namespace finray::app
