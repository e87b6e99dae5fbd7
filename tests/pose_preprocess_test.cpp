// Pose decoding under both label conventions, and image preprocessing. No device.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "vkservo/network/pose_output.hpp"
#include "vkservo/network/preprocess.hpp"
#include "vkservo/core/error.hpp"

namespace vkservo::network {
namespace {

Eigen::Isometry3d random_pose(std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-0.6, 0.6), shift(-0.02, 0.02);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(shift(rng), shift(rng), shift(rng));
  return t;
}

PoseVector to_vector(const Eigen::Isometry3d& t, double quaternion_scale) {
  const Eigen::Quaterniond q(t.linear());
  const Eigen::Vector3d p = t.translation();
  return {float(p.x()),
          float(p.y()),
          float(p.z()),
          float(q.w() * quaternion_scale),
          float(q.x() * quaternion_scale),
          float(q.y() * quaternion_scale),
          float(q.z() * quaternion_scale)};
}

TEST(PoseOutput, BothConventionsLeadBackToTheReferencePose) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Isometry3d a = random_pose(rng), b = random_pose(rng);
    // What a network trained on each convention outputs for (A, B); an unnormalised
    // quaternion (scale 2.5) must not matter.
    const PoseEstimate paper = decode_pose(to_vector(a * b.inverse(), 2.5), LabelConvention::paper);
    const PoseEstimate code = decode_pose(to_vector(b.inverse() * a, -0.5), LabelConvention::code);
    EXPECT_LT((paper.target(b).matrix() - a.matrix()).norm(), 1e-5) << "trial " << trial;
    EXPECT_LT((code.target(b).matrix() - a.matrix()).norm(), 1e-5) << "trial " << trial;
    EXPECT_NEAR(Eigen::Quaterniond(paper.delta.linear()).norm(), 1.0, 1e-12);
  }
}

TEST(PoseOutput, NonFiniteOrZeroQuaternionIsRefused) {
  EXPECT_THROW(decode_pose({0, 0, 0, 0, 0, 0, 0}, LabelConvention::paper), InputError);
  EXPECT_THROW(decode_pose({NAN, 0, 0, 1, 0, 0, 0}, LabelConvention::paper), InputError);
}

cv::Mat random_image(int rows, int cols, int type, uint64_t seed) {
  cv::Mat image(rows, cols, type);
  cv::RNG rng(seed);
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  return image;
}

TEST(Preprocess, CaffeMeanInBgrAtTheInputSize) {
  const cv::Mat image = random_image(7, 9, CV_8UC3, 1);
  const PreprocessSpec spec = PreprocessSpec::caffe_mean_bgr();
  const std::vector<float> x = preprocess(image, spec, 3, 7, 9);
  for (int y = 0; y < 7; ++y)
    for (int c = 0; c < 9; ++c)
      for (int ch = 0; ch < 3; ++ch)
        ASSERT_EQ(x[(ch * 7 + y) * 9 + c], image.at<cv::Vec3b>(y, c)[ch] - kCaffeMeanBgr[ch]);
}

TEST(Preprocess, UnitScaleInRgbFromGrayAndBgra) {
  const PreprocessSpec spec = PreprocessSpec::unit_scale();
  const cv::Mat gray = random_image(5, 6, CV_8UC1, 2);
  const std::vector<float> x = preprocess(gray, spec, 3, 5, 6);
  for (int i = 0; i < 30; ++i)
    for (int ch = 0; ch < 3; ++ch) ASSERT_FLOAT_EQ(x[ch * 30 + i], gray.data[i] / 255.0f);
  const cv::Mat bgra = random_image(5, 6, CV_8UC4, 3);
  const std::vector<float> y = preprocess(bgra, spec, 3, 5, 6);
  for (int i = 0; i < 30; ++i) {
    const cv::Vec4b p = bgra.at<cv::Vec4b>(i / 6, i % 6);
    ASSERT_FLOAT_EQ(y[i], p[2] / 255.0f);       // R first
    ASSERT_FLOAT_EQ(y[60 + i], p[0] / 255.0f);  // B last
  }
}

TEST(Preprocess, ResizesToTheNetworkInput) {
  const cv::Mat image = random_image(480, 640, CV_8UC3, 4);
  const PreprocessSpec spec = PreprocessSpec::unit_scale(false);
  const std::vector<float> x = preprocess(image, spec, 3, 227, 227);
  ASSERT_EQ(x.size(), 3u * 227 * 227);
  cv::Mat expected;
  cv::resize(image, expected, cv::Size(227, 227), 0, 0, cv::INTER_AREA);
  EXPECT_FLOAT_EQ(x[100 * 227 + 50], expected.at<cv::Vec3b>(100, 50)[0] / 255.0f);
}

TEST(Preprocess, BadImagesAreRefused) {
  const PreprocessSpec spec;
  EXPECT_THROW(preprocess(cv::Mat(), spec, 3, 4, 4), InputError);
  EXPECT_THROW(preprocess(cv::Mat(4, 4, CV_8UC2, cv::Scalar(0)), spec, 3, 4, 4), InputError);
  EXPECT_THROW(preprocess(cv::Mat(4, 4, CV_32FC3, cv::Scalar(0)), spec, 3, 4, 4), InputError);
  EXPECT_THROW(read_image("/nonexistent/image.png"), InputError);
}

}  // namespace
}  // namespace vkservo::network
