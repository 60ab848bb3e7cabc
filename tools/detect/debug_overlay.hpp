#pragma once
/// `alight detect --debug-out DIR`: a picture of what the detector did with
/// one frame — the threshold used (dark pixels tinted), the contours kept, the
/// fitted ellipses, the candidate triples, the identified triplet and the pad
/// reprojected at the pose found — with a line of text: the result, or why
/// nothing was found.

#include <landing/camera_model.hpp>
#include <landing/pad.hpp>
#include <vision/pad_detector.hpp>

#include <opencv2/core.hpp>

#include <string>

namespace landing::vision {

/// The overlay of `trace` and `result` on `image` (grey), scaled up to about
/// 800 px wide for small frames.
cv::Mat debug_overlay(const cv::Mat& image, const CameraModel& camera, const Pad& pad,
                      const DetectionResult& result, const DetectionTrace& trace);

}  // namespace landing::vision
