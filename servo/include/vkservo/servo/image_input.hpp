#pragma once
// An image file as 8-bit BGR, checked before it is decoded (core/image_file.hpp):
// InputError naming `what` and the path when it cannot be read.
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <string_view>

namespace vkservo::servo {

cv::Mat read_color_image(const std::filesystem::path& path, std::string_view what = "image");

}  // namespace vkservo::servo
