#include "tracking/hand_calibration.h"

#include <gtest/gtest.h>

#include "core/tracking/tracking_scene.h"
#include "base/error.h"
#include "object/object_shape.h"
#include "synth/primitive_scene.h"
#include "synth/scenario.h"
#include "synth/sr300_cameras.h"

namespace hoi {
namespace {

// Frames of a hand of another size than the model's, its fingers slowly closing, nothing else in view.
std::vector<Frame> framesOfAHand(const HandModel& true_hand, const RgbdCameraRig& rig, const HandPose& start, int count) {
  const std::shared_ptr<const ObjectShape> box = makeObjectByName("box");
  Eigen::Isometry3d away = Eigen::Isometry3d::Identity();
  away.translation() = Eigen::Vector3d(0, 0, -5);
  std::vector<Frame> frames;
  for (int k = 0; k < count; ++k) {
    HandPose theta = start;
    for (int f = 1; f < kFingerCount; ++f) theta[fingerDofBase(f) + 1] += 0.03 * k;
    Frame frame;
    frame.index = k;
    frame.depth = quantizeDepth(test::renderTrackingScene(rig.depth, &true_hand, theta, *box, away, 0.0).depth_m,
                                kSr300DepthScaleM);
    frames.push_back(frame);
  }
  return frames;
}

TEST(HandCalibration, FindsTheSizeOfAHandLongerAndNarrowerThanTheModel) {
  const RgbdCameraRig rig = sr300CameraRig();
  const HandModel model = HandModel::makeDefaultRightHand();
  const HandModel true_hand = model.scaled(1.1, 0.9);
  const HandPose start = model.restPose();
  Eigen::Isometry3d away = Eigen::Isometry3d::Identity();
  away.translation() = Eigen::Vector3d(0, 0, -5);
  TrackerOptions tracker;
  HandCalibrationOptions options;
  options.frames = 4;
  options.steps = 2;  // scales 0.85, 0.925, 1, 1.075, 1.15
  const HandCalibration c = calibrateHandSize(model, framesOfAHand(true_hand, rig, start, 4), kSr300DepthScaleM, rig,
                                              start, away, DepthPreprocessOptions{}, tracker, options);
  EXPECT_NEAR(c.length_scale, 1.1, 0.04) << c.summary();
  EXPECT_NEAR(c.width_scale, 0.9, 0.04) << c.summary();
  EXPECT_GT(c.score, c.unscaled_score);
  EXPECT_NEAR(c.hand.handLengthM(), model.handLengthM() * c.length_scale, 1e-12);
  EXPECT_EQ(c.candidates.size(), 9u);  // 5 lengths, then 4 more widths
  EXPECT_NE(c.summary().find("hand length"), std::string::npos);
}

TEST(HandCalibration, FramesWithoutTheHandAreAClearError) {
  const RgbdCameraRig rig = sr300CameraRig();
  const HandModel model = HandModel::makeDefaultRightHand();
  Frame empty;
  empty.depth = cv::Mat(rig.depth.height, rig.depth.width, CV_16UC1, cv::Scalar(0));
  Eigen::Isometry3d away = Eigen::Isometry3d::Identity();
  away.translation() = Eigen::Vector3d(0, 0, -5);
  HandCalibrationOptions options;
  options.frames = 2;
  EXPECT_THROW(calibrateHandSize(model, {empty, empty}, kSr300DepthScaleM, rig, model.restPose(), away,
                                 DepthPreprocessOptions{}, TrackerOptions{}, options),
               InputError);
  EXPECT_THROW(calibrateHandSize(model, {}, kSr300DepthScaleM, rig, model.restPose(), away, DepthPreprocessOptions{},
                                 TrackerOptions{}, options),
               InputError);
}

}  // namespace
}  // namespace hoi
