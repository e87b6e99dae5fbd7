// servo::CascadeEstimator: which stage answers, on random answers of stub estimators,
// and the checks on its stages.
#include <gtest/gtest.h>

#include <random>

#include "vkservo/core/angles.hpp"
#include "vkservo/core/error.hpp"
#include "vkservo/servo/cascade_estimator.hpp"
#include "vkservo/servo/servo_loop.hpp"

namespace vkservo::servo {
namespace {

constexpr double kDeg = kRadiansPerDegree;

// Answers a pose set from outside; counts its calls.
class StubEstimator : public PoseEstimator {
 public:
  explicit StubEstimator(LabelConvention convention = LabelConvention::paper) : convention_(convention) {}
  void set_reference(const cv::Mat&) override { ++references; }
  Pose estimate(const cv::Mat&) override {
    ++estimates;
    return answer;
  }
  LabelConvention convention() const override { return convention_; }
  Pose answer = Pose::Identity();
  int references = 0, estimates = 0;

 private:
  LabelConvention convention_;
};

Pose random_pose(std::mt19937& rng, double max_mm, double max_deg) {
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> n(0, 1);
  const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  return make_pose(dir * max_mm * u(rng) * 1e-3, Eigen::Quaterniond(Eigen::AngleAxisd(max_deg * u(rng) * kDeg, axis)));
}

TEST(CascadeEstimator, TheNarrowestStageWhoseReachHoldsTheGoalAnswers) {
  const unsigned seed = std::random_device{}();
  std::mt19937 rng(seed);
  std::vector<CascadeStage> stages;
  StubEstimator* stub[3];
  for (int k = 0; k < 3; ++k) {
    auto s = std::make_unique<StubEstimator>();
    stub[k] = s.get();
    stages.push_back({std::move(s)});
  }
  stages[1].reach_mm = 20, stages[1].reach_deg = 15;
  stages[2].reach_mm = 3, stages[2].reach_deg = 2.5;
  CascadeEstimator cascade(std::move(stages));
  cascade.set_reference(cv::Mat());
  for (int k = 0; k < 3; ++k) EXPECT_EQ(stub[k]->references, 1);
  int answered[3] = {0, 0, 0};
  for (int trial = 0; trial < 300; ++trial) {
    // Answers near, around and beyond the reaches, so every stage gets to answer.
    constexpr double kScaleMm[3] = {4, 25, 60}, kScaleDeg[3] = {3, 20, 40};
    for (int k = 0; k < 3; ++k) {
      const int scale = std::uniform_int_distribution<int>(0, 2)(rng);
      stub[k]->answer = random_pose(rng, kScaleMm[scale], kScaleDeg[scale]);
    }
    const bool coarse_trusted = translation_mm(stub[0]->answer) <= 20 && rotation_deg(stub[0]->answer) <= 15;
    const bool fine_trusted =
        coarse_trusted && translation_mm(stub[1]->answer) <= 3 && rotation_deg(stub[1]->answer) <= 2.5;
    const int expected = fine_trusted ? 2 : coarse_trusted ? 1 : 0;
    const int before[3] = {stub[0]->estimates, stub[1]->estimates, stub[2]->estimates};
    const Pose answer = cascade.estimate(cv::Mat());
    EXPECT_EQ(cascade.last_stage(), static_cast<size_t>(expected)) << "seed " << seed << " trial " << trial;
    EXPECT_TRUE(answer.isApprox(stub[expected]->answer)) << "seed " << seed;
    // A stage runs only when it may answer: the narrower ones are not asked in vain.
    const int asked[3] = {1, coarse_trusted, fine_trusted};
    for (int k = 0; k < 3; ++k) EXPECT_EQ(stub[k]->estimates - before[k], asked[k]) << "stage " << k;
    ++answered[expected];
  }
  // The random answers reach every stage (so each branch above was taken).
  for (int k = 0; k < 3; ++k) EXPECT_GT(answered[k], 0) << "stage " << k << ", seed " << seed;
}

TEST(CascadeEstimator, BadStagesAreClearErrors) {
  auto make = [](std::vector<std::pair<double, double>> reaches, LabelConvention last = LabelConvention::paper) {
    std::vector<CascadeStage> stages;
    for (size_t k = 0; k < reaches.size(); ++k)
      stages.push_back({std::make_unique<StubEstimator>(k + 1 == reaches.size() ? last : LabelConvention::paper),
                        reaches[k].first, reaches[k].second});
    return CascadeEstimator(std::move(stages));
  };
  EXPECT_NO_THROW(make({{0, 0}}));
  EXPECT_NO_THROW(make({{0, 0}, {20, 15}, {3, 2.5}}));
  EXPECT_THROW(CascadeEstimator({}), InputError);
  EXPECT_THROW(make({{0, 0}, {3, 2.5}, {20, 15}}), InputError);  // the reach widens
  EXPECT_THROW(make({{0, 0}, {-1, 2}}), InputError);
  EXPECT_THROW(make({{0, 0}, {20, 15}}, LabelConvention::code), InputError);
  std::vector<CascadeStage> empty_stage(1);
  try {
    CascadeEstimator cascade(std::move(empty_stage));
    FAIL() << "a stage without an estimator was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stage 0 has no estimator"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vkservo::servo
