#include "app/jobs/frame_claim.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace finray::app {
namespace {

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

std::filesystem::path claim_path(const std::filesystem::path& dir, int frame) {
  char name[32];
  std::snprintf(name, sizeof name, ".frame_%04d.claim", frame);
  return dir / name;
}

// The private file a process writes its stamp to before linking it to the
// claim's name: ".frame_NNNN.claim.tmp.HOST.PID".
std::string stamp_file_prefix(int frame) {
  char name[40];
  std::snprintf(name, sizeof name, ".frame_%04d.claim.tmp.", frame);
  return name;
}

bool process_is_gone(long long pid) { return pid > 0 && ::kill(pid_t(pid), 0) != 0 && errno == ESRCH; }

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Whether the claim text names a process that is gone or a claim too old.
bool is_stale(const std::string& stamp, double stale_after_s) {
  std::istringstream in(stamp);
  std::string host;
  long long pid = 0, when = 0;
  if (!(in >> host >> pid >> when)) return true;  // unreadable: not a claim finray wrote
  if (double(std::time(nullptr) - when) > stale_after_s) return true;
  return host == host_name() && process_is_gone(pid);
}

// Removes the temporary files of the claim's process for this frame: its
// half-written images (".frame_NNNN.tmpPID.*") and its claim stamp.
void remove_leftovers(const std::filesystem::path& dir, int frame, const std::string& stamp) {
  std::istringstream in(stamp);
  std::string host;
  long long pid = 0;
  if (!(in >> host >> pid) || host != host_name()) return;
  char image[48];
  std::snprintf(image, sizeof image, ".frame_%04d.tmp%lld.", frame, pid);
  const std::string stamp_file = stamp_file_prefix(frame) + host + "." + std::to_string(pid);
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(image, 0) == 0 || name == stamp_file) std::filesystem::remove(e.path(), ec);
  }
}

// Removes stamp files of this frame left by processes of this host that died
// before their stamp became a claim (so no claim names them).
void remove_orphan_stamps(const std::filesystem::path& dir, int frame) {
  const std::string prefix = stamp_file_prefix(frame) + host_name() + ".";
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string pid = name.substr(prefix.size());
    if (!pid.empty() && pid.find_first_not_of("0123456789") == std::string::npos && process_is_gone(std::stoll(pid)))
      std::filesystem::remove(e.path(), ec);
  }
}

}  // namespace

std::string claim_stamp() {
  return host_name() + " " + std::to_string(::getpid()) + " " + std::to_string(std::time(nullptr)) + "\n";
}

std::optional<FrameClaim> FrameClaim::acquire(const std::filesystem::path& dir, int frame, double stale_after_s) {
  const std::filesystem::path path = claim_path(dir, frame);
  // The stamp is written to a private file first and then linked to the
  // claim's name: link() fails if the name exists, atomically, so a claim is
  // never seen empty or half-written by another process.
  const std::filesystem::path mine = dir / (stamp_file_prefix(frame) + host_name() + "." + std::to_string(::getpid()));
  {
    const int fd = ::open(mine.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) throw std::runtime_error("cannot claim a frame in " + dir.string() + ": " + std::strerror(errno));
    const std::string stamp = claim_stamp();
    const bool ok = ::write(fd, stamp.data(), stamp.size()) == ssize_t(stamp.size());
    ::close(fd);
    if (!ok) {
      ::unlink(mine.c_str());
      throw std::runtime_error("cannot write the claim " + path.string());
    }
  }
  struct Cleanup {
    const std::filesystem::path& p;
    ~Cleanup() { ::unlink(p.c_str()); }
  } cleanup{mine};
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (::link(mine.c_str(), path.c_str()) == 0) {
      remove_orphan_stamps(dir, frame);
      return FrameClaim(path);
    }
    if (errno != EEXIST)
      throw std::runtime_error("cannot claim a frame in " + dir.string() + ": " + std::strerror(errno));
    // Held: by a live process (skip the frame), or stale (take it over once).
    const std::string stamp = read_all(path);
    if (attempt > 0 || !is_stale(stamp, stale_after_s)) return std::nullopt;
    if (read_all(path) != stamp) return std::nullopt;  // somebody else just took it over
    remove_leftovers(dir, frame, stamp);
    ::unlink(path.c_str());
  }
  return std::nullopt;
}

FrameClaim::FrameClaim(FrameClaim&& other) noexcept : path_(std::move(other.path_)) { other.path_.clear(); }

FrameClaim::~FrameClaim() {
  if (!path_.empty()) ::unlink(path_.c_str());
}

}  // namespace finray::app
