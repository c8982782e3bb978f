#include "app/jobs/video.h"

#include "core/atomic_file.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace finray::app {

void make_video(const std::filesystem::path& frames_dir, int first, int count, double rate,
                const std::filesystem::path& video) {
  if (count < 1) throw std::runtime_error("no frames to make a video from");
  create_parent_folder(video);
  const std::filesystem::path tmp = temporary_path_for(video);
  const std::vector<std::string> args = {"ffmpeg",
                                         "-y",
                                         "-loglevel",
                                         "error",
                                         "-framerate",
                                         std::to_string(rate),
                                         "-start_number",
                                         std::to_string(first),
                                         "-i",
                                         (frames_dir / "frame_%04d.png").string(),
                                         "-frames:v",
                                         std::to_string(count),
                                         "-vf",
                                         "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                         "-c:v",
                                         "libx264",
                                         "-pix_fmt",
                                         "yuv420p",
                                         "-movflags",
                                         "+faststart",
                                         tmp.string()};
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid;
  if (const int err = posix_spawnp(&pid, "ffmpeg", nullptr, nullptr, argv.data(), environ); err != 0)
    throw std::runtime_error(err == ENOENT ? "ffmpeg is not installed (apt-get install ffmpeg, or scripts/install-deps)"
                                           : std::string("cannot run ffmpeg: ") + std::strerror(err));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    discard_temporary(tmp);
    throw std::runtime_error("ffmpeg failed making " + video.string());
  }
  commit_temporary(tmp, video);
}

}  // namespace finray::app
