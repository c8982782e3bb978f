// The tracking files' CSV layouts read as the file has them, for
// track_file.cpp to bring into the world: DeepLabCut's keypoints, SLEAP's
// analysis CSV, rows of trajectories, midlines or tail angles; the layout
// found from the header when the scene does not name it.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "app/scene/csv_table.h"
#include "app/scene/track_file.h"
#include "core/vecmath.h"

namespace finray::app {

// One individual as the file has it: its times in the file's seconds, its
// points in the file's units and plane.
struct RawFish {
  std::string id;
  std::vector<double> times;
  std::vector<Vec3d> points;                // [frame * k + j]; NaN: missing
  std::vector<double> headings;             // per frame, radians in the file's plane (NaN: not given)
  std::vector<std::vector<double>> angles;  // tail angles: per frame, radians, one per segment
};

struct RawTrack {
  std::vector<RawFish> fish;
  int points = 1;                        // per frame of each fish
  std::vector<std::string> point_names;  // keypoints', in the file's order
  bool three_d = false;
  bool headings = false;
};

// `s` split at each `by`.
std::vector<std::string> split(const std::string& s, char by);

// The raw track by the layout the scene names or the header shows; `format` and `meta` filled.
// A file finray wrote names its midline's keypoints, which `desc` takes when it names none.
RawTrack read_raw(CsvReader& csv, TrackDesc& desc, double frame_rate, TrackFormat& format,
                  std::map<std::string, std::string>& meta, std::vector<std::string>& warnings);

}  // namespace finray::app
