#pragma once
// Reads the golden files written by tools/make_fixtures.py.
#include <opencv2/core/mat.hpp>

#include <array>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "cpu_network.hpp"
#include "vkservo/network/network_desc.hpp"
#include "vkservo/network/pose_output.hpp"
#include "vkservo/network/preprocess.hpp"

namespace vkservo::testing {

inline std::string fixture(const std::string& name) { return std::string(VKSERVO_FIXTURE_DIR) + "/" + name; }

struct GoldenPair {
  cv::Mat image_a, image_b;  // 8-bit BGR at the model's input size
  std::array<float, 7> pose;
};

inline std::vector<GoldenPair> read_golden(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  uint32_t header[4];
  if (bytes.size() < 20 || bytes.compare(0, 4, "VKSG") != 0) throw std::runtime_error(path + ": not a golden file");
  std::memcpy(header, bytes.data() + 4, sizeof header);
  const auto [version, pairs, height, width] = std::tuple(header[0], header[1], header[2], header[3]);
  const size_t image = size_t{height} * width * 3, record = 2 * image + 7 * sizeof(float);
  if (version != 1 || bytes.size() != 20 + pairs * record) throw std::runtime_error(path + ": bad size or version");
  std::vector<GoldenPair> result;
  for (uint32_t p = 0; p < pairs; ++p) {
    const char* at = bytes.data() + 20 + p * record;
    GoldenPair pair;
    pair.image_a = cv::Mat(static_cast<int>(height), static_cast<int>(width), CV_8UC3);
    pair.image_b = cv::Mat(static_cast<int>(height), static_cast<int>(width), CV_8UC3);
    std::memcpy(pair.image_a.data, at, image);
    std::memcpy(pair.image_b.data, at + image, image);
    std::memcpy(pair.pose.data(), at + 2 * image, sizeof pair.pose);
    result.push_back(pair);
  }
  return result;
}

// fp32 on both sides through a dozen layers in different summation orders; the error
// is relative to the largest output (see reference::relative_error).
constexpr double kParityTolerance = 1e-4;

inline std::vector<float> prepare(const network::NetworkDesc& desc, const cv::Mat& image) {
  return network::preprocess(image, desc.preprocess, desc.channels, desc.height, desc.width);
}

// The 7 outputs as PyTorch gives them: translation and the normalised quaternion.
inline std::vector<double> normalised(const network::PoseVector& raw) {
  const PoseVector7 v = to_vector(network::decode_pose(raw, LabelConvention::paper).delta);
  const double sign = raw[3] < 0 ? -1 : 1;  // to_vector picks w >= 0; PyTorch keeps the sign
  return {v[0], v[1], v[2], sign * v[3], sign * v[4], sign * v[5], sign * v[6]};
}

inline double error_against(const std::vector<double>& got, const std::array<float, 7>& expected) {
  const std::vector<double> e(expected.begin(), expected.end());
  std::vector<float> g(got.begin(), got.end());
  return reference::relative_error(g, e);
}

}  // namespace vkservo::testing
