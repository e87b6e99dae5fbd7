#include "vkservo/servo/sim/image_output.hpp"

#include <opencv2/imgcodecs.hpp>
#include <string_view>

#include "vkservo/core/error.hpp"
#include "vkservo/core/files.hpp"

namespace vkservo::servo::sim {

void write_image(const std::filesystem::path& path, const cv::Mat& image, const std::vector<int>& params) {
  const std::string extension = path.extension().string();
  std::vector<unsigned char> encoded;
  try {
    if (extension.empty() || !cv::haveImageWriter(path.string()) || !cv::imencode(extension, image, encoded, params))
      throw InputError("cannot write " + path.string() + ": not an image file name OpenCV can write (e.g. image.png)");
  } catch (const cv::Exception& error) {
    throw InputError("cannot write " + path.string() + ": " + error.msg);
  }
  write_file_atomically(path, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
}

}  // namespace vkservo::servo::sim
