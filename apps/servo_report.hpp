#pragma once
// Pictures of a servo run: the camera's images side by side, and the error against
// the true reference per iteration (log scale).
#include <filesystem>

#include "vkservo/servo/servo_loop.hpp"

namespace vkservo::apps {

void write_image_strip(const servo::ServoResult& result, const cv::Mat& reference, const std::filesystem::path& path);
void write_error_plot(const servo::ServoResult& result, const std::filesystem::path& path);

}  // namespace vkservo::apps
