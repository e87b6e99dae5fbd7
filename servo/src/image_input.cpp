#include "vkservo/servo/image_input.hpp"

#include <opencv2/imgcodecs.hpp>
#include <string>

#include "vkservo/core/error.hpp"
#include "vkservo/core/image_file.hpp"

namespace vkservo::servo {

cv::Mat read_color_image(const std::filesystem::path& path, std::string_view what) {
  const std::string bytes = read_image_file(path, what);
  const std::string name = std::string(what) + " " + path.string();
  cv::Mat image;
  try {
    image = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data())),
                         cv::IMREAD_COLOR);
  } catch (const cv::Exception& error) {
    throw InputError(name + ": cannot read the image: " + error.msg);
  }
  if (image.empty()) throw InputError(name + ": cannot read the image");
  return image;
}

}  // namespace vkservo::servo
