#pragma once
// Images written whole or not at all: encoded in memory by the path's extension, then
// put in place by write_file_atomically (a unique temporary, renamed).
#include <filesystem>
#include <opencv2/core.hpp>
#include <vector>

namespace vkservo::servo::sim {

// InputError naming the path when OpenCV has no encoder for its extension, the encoder
// fails, or the file cannot be written (a full disk included).
void write_image(const std::filesystem::path& path, const cv::Mat& image, const std::vector<int>& params = {});

}  // namespace vkservo::servo::sim
