// The labels of a rendered frame, what a vision dataset is made of, and the
// dataset's files gathered from them: COCO (detection, segmentation,
// keypoints) and the MOT Challenge's tracking layout.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/jobs/render_job.h"
#include "app/export/track_export.h"
#include "renderer/camera_rays.h"

namespace finray::app {

// The keypoints every fish is labelled with, in the COCO category's order.
inline constexpr std::array<const char*, 9> kLabelKeypoints = {"snout",           "eye_left",        "eye_right",
                                                               "dorsal_origin",   "pectoral_left",   "pectoral_right",
                                                               "caudal_peduncle", "tail_fork_upper", "tail_fork_lower"};

// COCO's run-length encoding of the pixels of `ids` (row-major, w x h) equal
// to `id`: column-major runs, the first one of zeros (uncompressed counts).
std::vector<std::uint32_t> coco_rle(const std::vector<std::uint32_t>& ids, int w, int h, std::uint32_t id);
// The same for every id but 0 that `ids` holds, in one pass.
std::map<std::uint32_t, std::vector<std::uint32_t>> coco_rles(const std::vector<std::uint32_t>& ids, int w, int h);

// Labels each frame a FrameRenderer renders (Scene::labels): per fish its
// visible region, box and area, its keypoints with COCO's visibility (found
// by a ray from the camera) and its pose in metres (the 3D midline, the
// keypoints, the body's middle): frame_NNNN.labels.json.
class FrameLabeller {
 public:
  FrameLabeller(const Scene& scene, const FrameRenderer& renderer);
  nlohmann::json label(int frame, const FrameTruth& truth) const;

 private:
  struct Kind {
    const swim::Rig* rig;
    std::string name;
    std::vector<MeshKeypoint> points;  // on the surface (labels.cpp's surface_keypoints)
  };
  struct View {  // the frame's camera
    render::Camera camera;
    render::CameraRays rays;
    int w, h;
  };
  // Fish i's pose and keypoints at `frame` (its pixels are label()'s).
  nlohmann::json fish_labels(std::size_t i, int frame, double time, const View& view) const;
  const Scene& scene_;
  const FrameRenderer& renderer_;
  std::vector<Kind> kinds_;
};

// DIR/frame_NNNN.labels.json
std::filesystem::path labels_path(const std::filesystem::path& dir, int frame);

// A shot of a dataset: its folder, relative to the dataset's ("." for a
// dataset of one shot), how many frames it has, and which of them the
// dataset takes (--frames).
struct ShotFolder {
  std::filesystem::path folder;
  int frame_count = 0;
  std::vector<int> frames;
};
// The dataset in `dir` gathered from the labels of its shots' frames whose
// image and labels are both written: annotations.json (COCO; an image's id
// is fixed by its shot and frame) and, in each shot's folder with more than
// one fish, mot.txt (the MOT Challenge's frame, id, box, confidence 1, then
// x, y, z in metres). Returns the number of images listed.
std::size_t write_dataset_files(const std::filesystem::path& dir, std::span<const ShotFolder> shots);

}  // namespace finray::app
