// The servo loop with oracle estimators (no device, no network), and the insertion model.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "vkservo/core/angles.hpp"
#include "vkservo/core/error.hpp"
#include "vkservo/servo/insertion_model.hpp"
#include "vkservo/servo/oracle_estimator.hpp"
#include "vkservo/servo/servo_loop.hpp"
#include "vkservo/servo/sim/dataset.hpp"
#include "vkservo/servo/sim/simulated_arm.hpp"

namespace vkservo::servo {
namespace {

constexpr double kDeg = kRadiansPerDegree;

// Table I of the paper, transcribed here from its LaTeX source: rows 0.00 ... 2.25 deg,
// columns 0.0 ... 0.7 mm.
const char* kPaperTable[10] = {"1111111x", "1111111x", "11111xxx", "1111xxxx", "111xxxxx",
                               "111xxxxx", "11xxxxxx", "11xxxxxx", "11xxxxxx", "xxxxxxxx"};

TEST(InsertionModel, EveryCellOfThePapersTable) {
  for (int r = 0; r < 10; ++r)
    for (int t = 0; t < 8; ++t) {
      const bool expected = kPaperTable[r][t] == '1';
      EXPECT_EQ(insertion_succeeds(0.1 * t, 0.25 * r), expected) << t * 0.1 << " mm, " << r * 0.25 << " deg";
      // Just below a cell's values belongs to that cell too.
      if (t > 0 && r > 0) {
        EXPECT_EQ(insertion_succeeds(0.1 * t - 0.03, 0.25 * r - 0.1), expected);
      }
    }
}

TEST(InsertionModel, TheIssuesExamplesAndBeyondTheTable) {
  EXPECT_TRUE(insertion_succeeds(0.6, 0.25));
  EXPECT_FALSE(insertion_succeeds(0.6, 0.5));
  for (double t = 0; t <= 0.7; t += 0.1) EXPECT_FALSE(insertion_succeeds(t, 2.25));
  EXPECT_FALSE(insertion_succeeds(0.71, 0.0));
  EXPECT_FALSE(insertion_succeeds(0.0, 2.3));
  EXPECT_FALSE(insertion_succeeds(NAN, 0.0));
  AxisErrors e;
  e.x_mm = 0.2, e.y_mm = 0.55, e.z_mm = 0.1, e.yaw_deg = 0.2;
  EXPECT_TRUE(insertion_succeeds(e));  // judged by its largest components: (0.55, 0.2) -> cell (0.6, 0.25)
  e.pitch_deg = 0.3;
  EXPECT_FALSE(insertion_succeeds(e));    // (0.55, 0.3) -> cell (0.6, 0.5)
  for (int axis = 0; axis < 6; ++axis) {  // a NaN on any axis, not only the first of its three
    double v[6] = {0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
    v[axis] = NAN;
    EXPECT_FALSE(insertion_succeeds(AxisErrors{v[0], v[1], v[2], v[3], v[4], v[5]})) << "axis " << axis;
  }
}

// largest_inserting_scale (and the one-shot forecast on it) needs every success to have
// only successes at less translation and less rotation: growing an error never brings it
// back into the table.
TEST(InsertionModel, TheTableIsClosedDownwards) {
  for (int r = 0; r < 10; ++r)
    for (int t = 0; t < 8; ++t) {
      if (!tolerance_table(t, r)) continue;
      for (int r2 = 0; r2 <= r; ++r2)
        for (int t2 = 0; t2 <= t; ++t2) {
          EXPECT_TRUE(tolerance_table(t2, r2)) << t << "," << r << " -> " << t2 << "," << r2;
        }
    }
}

AxisErrors scaled(const AxisErrors& e, double s) {
  return {s * e.x_mm, s * e.y_mm, s * e.z_mm, s * e.roll_deg, s * e.pitch_deg, s * e.yaw_deg};
}

TEST(InsertionModel, LargestInsertingScaleWorkedByHand) {
  AxisErrors e;
  e.y_mm = 0.3;
  EXPECT_DOUBLE_EQ(largest_inserting_scale(e), 2.0);  // 0.6 mm at no rotation
  e.pitch_deg = 0.5;
  // Cells (0.6 mm, 0.25 deg) 0.5x, (0.4, 0.5) 1x, (0.3, 0.75) 1x, (0.2, 1.25) 0.67x: 1x.
  EXPECT_DOUBLE_EQ(largest_inserting_scale(e), 1.0);
  e.y_mm = 0;
  EXPECT_DOUBLE_EQ(largest_inserting_scale(e), 4.0);  // 2.0 deg at no translation
  EXPECT_EQ(largest_inserting_scale(AxisErrors{}), std::numeric_limits<double>::infinity());
  e.roll_deg = NAN;
  EXPECT_EQ(largest_inserting_scale(e), 0.0);
  e.roll_deg = 0, e.z_mm = std::numeric_limits<double>::infinity();
  EXPECT_EQ(largest_inserting_scale(e), 0.0);
}

TEST(InsertionModel, LargestInsertingScaleIsWhereTheTableFlips) {
  // Against the table lookup itself on fresh random errors: inserted just below the
  // scale, not just above it (the lookup's grid rounding is the independent path).
  const unsigned seed = std::random_device{}();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> mm(0, 1.0), deg(0, 3.0);
  for (int k = 0; k < 2000; ++k) {
    const AxisErrors e{mm(rng), mm(rng), mm(rng), deg(rng), deg(rng), deg(rng)};
    const double s = largest_inserting_scale(e);
    ASSERT_GT(s, 0) << "seed " << seed;
    EXPECT_TRUE(insertion_succeeds(scaled(e, s * (1 - 1e-6)))) << "seed " << seed << " pair " << k;
    EXPECT_FALSE(insertion_succeeds(scaled(e, s * (1 + 1e-6)))) << "seed " << seed << " pair " << k;
  }
}

// The oracle ignores images: the loop's logic alone, fast.
class BlankCamera : public Camera {
 public:
  cv::Mat capture() override { return {}; }
};

class BlindCamera : public Camera {
 public:
  cv::Mat capture() override { throw InputError("the camera looks away from the scene (nothing visible)"); }
};

// 3 cm in a random direction and 20 degrees about a random axis away from `reference`.
Pose offset_start(const Pose& reference, std::mt19937& rng, double mm, double deg) {
  std::normal_distribution<double> n(0, 1);
  const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  return make_pose(dir * mm * 1e-3, Eigen::Quaterniond(Eigen::AngleAxisd(deg * kDeg, axis))) * reference;
}

TEST(ServoLoop, NoisyOracleEndsWithinTheInsertionToleranceFromFarAway) {
  // The paper's single-shot claim: errors below 0.6 mm and 0.4 degrees per axis.
  std::mt19937 rng(2026);
  int successes = 0, converged = 0, iterations = 0;
  const int trials = 200;
  for (int trial = 0; trial < trials; ++trial) {
    const Pose reference = sim::sample_pose(rng);
    sim::SimulatedRobot robot(offset_start(reference, rng, 30.0, 20.0));
    OracleEstimator oracle(robot, reference, {0.6, 0.4, 1.0, static_cast<uint32_t>(trial + 1)});
    BlankCamera camera;
    ServoRun run;
    run.true_reference = reference;
    const ServoResult result = run_servo({}, oracle, camera, robot, run);
    converged += result.status == ServoStatus::converged;
    successes += insertion_succeeds(*result.final_error);
    iterations += static_cast<int>(result.iterations.size());
  }
  const double rate = 100.0 * successes / trials;
  std::cout << "noisy oracle (+-0.6 mm, +-0.4 deg per axis) from 30 mm / 20 deg: " << successes << "/" << trials
            << " insertions succeed (" << rate << "%), " << converged << " converged, " << double(iterations) / trials
            << " images per trial on average\n";
  EXPECT_EQ(converged, trials);
  EXPECT_GE(rate, 97.5);
}

TEST(ServoLoop, AnEstimatorThatUndershootsByHalfStillConverges) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose reference = sim::sample_pose(rng);
    sim::SimulatedRobot robot(offset_start(reference, rng, 30.0, 20.0));
    OracleEstimator oracle(robot, reference, {0.0, 0.0, 0.5, 1});
    BlankCamera camera;
    ServoRun run;
    run.true_reference = reference;
    const ServoResult result = run_servo({}, oracle, camera, robot, run);
    EXPECT_EQ(result.status, ServoStatus::converged) << result.reason;
    // It stops on its own (halved) estimate being below the stop thresholds, so the
    // true error is at most twice them: the loop cannot see a bias, only survive it.
    EXPECT_LE(translation_mm(result.final_pose * reference.inverse()), 2 * run.options.stop_translation_mm);
    EXPECT_LE(rotation_deg(result.final_pose * reference.inverse()), 2 * run.options.stop_rotation_deg);
  }
}

// The network beyond its trained range (B2's iterative trials 12 and 15): a goal 20 mm off
// reported a few mm off, the estimate growing at each step in. Growth alone is no sign of
// divergence until it goes on for longer than such an approach takes.
TEST(ServoLoop, AnEstimateThatGrowsAsAFarGoalComesIntoRangeStillConverges) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    const Pose reference = sim::sample_pose(rng);
    const Pose start = offset_start(reference, rng, 20.0, 2.0);
    auto run_from_start = [&](int growth_limit) {
      sim::SimulatedRobot robot(start);
      OracleEstimator saturating(robot, reference, {0.1, 0.05, 1.0, static_cast<uint32_t>(trial + 1), 6.0});
      BlankCamera camera;
      ServoRun run;
      run.true_reference = reference;
      run.options.growth_limit = growth_limit;
      return run_servo({}, saturating, camera, robot, run);
    };
    const ServoResult result = run_from_start(ServoOptions{}.growth_limit);
    EXPECT_EQ(result.status, ServoStatus::converged) << "trial " << trial << ": " << result.reason;
    EXPECT_TRUE(insertion_succeeds(*result.final_error)) << "trial " << trial;
    int grown = 0, longest = 0;  // the longest run of growing estimates on the way in
    for (size_t k = 1; k < result.iterations.size(); ++k) {
      const bool grew = result.iterations[k].step_mm > result.iterations[k - 1].step_mm && !result.iterations[k].fine;
      grown = grew ? grown + 1 : 0;
      longest = std::max(longest, grown);
    }
    EXPECT_GE(longest, 4) << "trial " << trial << ": the approach must grow the estimate for the test to bite";
    EXPECT_EQ(run_from_start(longest).status, ServoStatus::diverged) << "trial " << trial;
  }
}

TEST(ServoLoop, FarStartsMoveInStepsNoLongerThanTheTrustRegion) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const Pose reference = sim::sample_pose(rng);
    sim::SimulatedRobot robot(offset_start(reference, rng, 100.0, 30.0));
    OracleEstimator oracle(robot, reference, {0.3, 0.2, 1.0, static_cast<uint32_t>(trial + 1)});
    BlankCamera camera;
    ServoRun run;
    run.true_reference = reference;
    const ServoResult result = run_servo({}, oracle, camera, robot, run);
    EXPECT_EQ(result.status, ServoStatus::converged) << result.reason;
    EXPECT_GE(result.iterations.size(), 10u);  // 100 mm in steps of at most 10 mm
    for (const ServoIteration& it : result.iterations) {
      // The tool's own travel and turn (poses are of the tool in the default frame).
      EXPECT_LE((it.command.translation() - it.pose.translation()).norm() * 1000, run.options.max_step_mm + 1e-6);
      EXPECT_LE(rotation_deg(Pose(it.command.linear() * it.pose.linear().transpose())),
                run.options.max_step_deg + 1e-6);
    }
  }
}

// Always the same small step: what a network reports along a direction it cannot see.
class StuckEstimator : public PoseEstimator {
 public:
  void set_reference(const cv::Mat&) override {}
  Pose estimate(const cv::Mat&) override { return make_pose({0, 1.5e-3, 0}, Eigen::Quaterniond::Identity()); }
  LabelConvention convention() const override { return LabelConvention::paper; }
};

TEST(ServoLoop, AnEstimateThatDoesNotShrinkAsTheRobotMovesEndsTheRunBeforeItWandersOff) {
  sim::SimulatedRobot robot(Pose::Identity());
  StuckEstimator stuck;
  BlankCamera camera;
  ServoRun run;
  const ServoResult result = run_servo({}, stuck, camera, robot, run);
  EXPECT_EQ(result.status, ServoStatus::diverged) << result.reason;
  EXPECT_NE(result.reason.find("drifted"), std::string::npos) << result.reason;
  // Stopped just past the drift limit (one fine step is 0.45 mm), not after 60 images.
  const double travelled = result.final_pose.translation().norm() * 1000;
  EXPECT_GT(travelled, run.options.max_fine_drift_mm);
  EXPECT_LT(travelled, run.options.max_fine_drift_mm + 1.0);
}

TEST(ServoLoop, AnEstimatorPointingAwayDiverges) {
  const Pose reference = Pose::Identity();
  sim::SimulatedRobot robot(pose_from_rpy({0.01, 0, 0}, 0, 0, 0));
  OracleEstimator oracle(robot, reference, {0.0, 0.0, -0.8, 1});
  BlankCamera camera;
  const ServoResult result = run_servo({}, oracle, camera, robot, {});
  EXPECT_EQ(result.status, ServoStatus::diverged) << result.reason;
}

TEST(ServoLoop, AStartOutsideTheWorkspaceComesBackButNoMoveGoesFartherOut) {
  BlankCamera camera;
  {  // 180 mm out, beyond the 150 mm box: the moves towards the reference are allowed
    const Pose reference = Pose::Identity();
    sim::SimulatedRobot robot(pose_from_rpy({0.18, 0.02, 0}, 0, 0, 0.1));
    OracleEstimator oracle(robot, reference, {0.2, 0.1, 1.0, 3});
    ServoRun run;
    run.true_reference = reference;
    run.options.max_iterations = 100;
    const ServoResult result = run_servo({}, oracle, camera, robot, run);
    EXPECT_EQ(result.status, ServoStatus::converged) << result.reason;
  }
  {  // 145 mm out, inside it: an estimate pointing away is stopped at the edge
    sim::SimulatedRobot robot(pose_from_rpy({0.145, 0, 0}, 0, 0, 0));
    OracleEstimator away(robot, Pose::Identity(), {0.0, 0.0, -0.8, 1});
    const ServoResult result = run_servo({}, away, camera, robot, {});
    EXPECT_EQ(result.status, ServoStatus::diverged);
    EXPECT_NE(result.reason.find("leaves the workspace"), std::string::npos) << result.reason;
    EXPECT_LE(translation_mm(result.final_pose), 150.0);  // the move out was not made
  }
}

TEST(ServoLoop, ACameraThatSeesNothingEndsTheRunAsDiverged) {
  sim::SimulatedRobot robot(Pose::Identity());
  OracleEstimator oracle(robot, Pose::Identity(), {});
  BlindCamera camera;
  const ServoResult result = run_servo({}, oracle, camera, robot, {});
  EXPECT_EQ(result.status, ServoStatus::diverged);
  EXPECT_NE(result.reason.find("nothing visible"), std::string::npos) << result.reason;
}

TEST(ServoLoop, BadStartPoseOrOptionsAreRefused) {
  Pose nan_pose = Pose::Identity();
  nan_pose.translation().x() = NAN;
  EXPECT_THROW(sim::SimulatedRobot{nan_pose}, InputError);
  sim::SimulatedRobot robot(Pose::Identity());
  OracleEstimator oracle(robot, Pose::Identity(), {});
  BlankCamera camera;
  ServoRun run;
  run.options.gain = 0;
  EXPECT_THROW(run_servo({}, oracle, camera, robot, run), InputError);
  run.options = {};
  run.true_reference = nan_pose;
  EXPECT_THROW(run_servo({}, oracle, camera, robot, run), InputError);
}

TEST(ServoLoop, WithTheRenderedCameraInTheLoop) {
  const sim::Renderer renderer(sim::connector_scene({'B', 2}));
  std::mt19937 rng(3);
  const Pose reference = sim::sample_pose(rng);
  sim::SimulatedRobot robot(offset_start(reference, rng, 15.0, 8.0));
  OracleEstimator oracle(robot, reference, {0.3, 0.2, 1.0, 5});
  sim::SimulatedCamera camera(renderer, robot, {});
  ServoRun run;
  run.true_reference = reference;
  run.keep_images = true;
  const ServoResult result = run_servo(renderer.render(reference), oracle, camera, robot, run);
  EXPECT_EQ(result.status, ServoStatus::converged) << result.reason;
  ASSERT_EQ(result.images.size(), result.iterations.size());
  EXPECT_EQ(result.images.front().size(), cv::Size(640, 480));
}

}  // namespace
}  // namespace vkservo::servo
