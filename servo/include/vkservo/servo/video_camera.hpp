#pragma once
// A servo::Camera on frames from outside the simulator, through OpenCV: a camera
// ("/dev/video0", or an index such as "0"), a video file, an image folder (its images in
// name order) or a glob pattern ("frames/*.png"). With it a robot needs only its own
// servo::Robot to run the servo loop.
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "vkservo/servo/interfaces.hpp"

namespace cv {
class VideoCapture;
}

namespace vkservo::servo {

class VideoCamera : public Camera {
 public:
  // InputError naming the source when it cannot be opened or holds no frame.
  explicit VideoCamera(const std::string& source);
  ~VideoCamera() override;

  // The next frame, 8-bit BGR; InputError at the end of a file, folder or pattern, or
  // when a camera stops giving frames.
  cv::Mat capture() override;
  // The next frame into `frame`; false at the end (no error).
  bool read(cv::Mat& frame);
  // Frames read so far.
  int frames_read() const { return frames_read_; }
  // Frames per second the source reports (0 when it does not say: folders, some cameras).
  double fps() const;
  const std::string& source() const { return source_; }
  bool is_live() const { return live_; }  // a camera, not a recording

 private:
  std::string source_;
  std::unique_ptr<cv::VideoCapture> capture_;  // camera or video file
  std::vector<std::string> files_;             // folder or pattern
  size_t next_file_ = 0;
  int frames_read_ = 0;
  bool live_ = false;
};

}  // namespace vkservo::servo
