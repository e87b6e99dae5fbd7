#pragma once
// A video written frame by frame and put in place whole: Motion JPEG in AVI, which
// OpenCV writes itself (no codec library needed) and every player reads. Frames go to a
// hidden temporary beside the path; finish() renames it, and a writer destroyed before
// finish() removes it, so a killed or failed run leaves no half video under the name.
#include <filesystem>
#include <memory>
#include <opencv2/core/mat.hpp>

namespace cv {
class VideoWriter;
}

namespace vkservo::servo {

class VideoOutput {
 public:
  // InputError naming the path unless it ends in .avi and its folder exists.
  VideoOutput(const std::filesystem::path& path, double fps);
  ~VideoOutput();
  // 8-bit BGR frames of one size (the first frame's); InputError otherwise.
  void write(const cv::Mat& frame);
  void finish();
  int frames() const { return frames_; }
  static constexpr int kQuality = 100;  // JPEG quality of each frame

 private:
  std::filesystem::path path_, temporary_;
  double fps_;
  std::unique_ptr<cv::VideoWriter> writer_;
  cv::Size size_;
  int frames_ = 0;
  bool finished_ = false;
};

}  // namespace vkservo::servo
