// Frames to video with ffmpeg (libx264, yuv420p), run as a child process.
#pragma once

#include <filesystem>

namespace finray::app {

// Encodes DIR/frame_NNNN.png for frames first .. first+count-1 at `rate`
// frames per second into `video`, written to a temporary name and renamed.
// yuv420p needs even sizes, so an odd width or height is padded by one pixel.
// Throws std::runtime_error when ffmpeg is missing or fails.
void make_video(const std::filesystem::path& frames_dir, int first, int count, double rate,
                const std::filesystem::path& video);

}  // namespace finray::app
