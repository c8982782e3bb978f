// OpenCV's side of the photo fish (fish/photo.h): the conversions and the
// mask operations its sources share. Private to fish/photo_*.cpp: nothing
// else in finray includes OpenCV.
#pragma once

#include <opencv2/imgproc.hpp>

#include "fish/photo.h"

namespace finray::fish {

inline cv::Mat3f to_mat(const PhotoImage& p) {
  return cv::Mat3f(p.height, p.width, reinterpret_cast<cv::Vec3f*>(const_cast<Vec3f*>(p.rgb.data()))).clone();
}

// The 8-connected components of `mask`: their labels (0 the rest), and
// each label's area and bounding box.
struct Components {
  cv::Mat1i labels;
  std::vector<int> area;      // per label (label 0: 0)
  std::vector<cv::Rect> box;  // per label
};
Components components(const cv::Mat1b& mask);

// The mask with the background's pockets that the border cannot reach filled.
cv::Mat1b fill_holes(const cv::Mat1b& mask);
// The largest 8-connected component of `mask` (none: all zero); the second's area in `second_area`.
cv::Mat1b largest_component(const cv::Mat1b& mask, int* second_area = nullptr);

}  // namespace finray::fish
