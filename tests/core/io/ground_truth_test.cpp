// io/ground_truth.h: ground_truth.json read back, and what is not physical refused with its field.
#include "io/ground_truth.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "base/error.h"

namespace hoi {
namespace {

nlohmann::json smallTruth() {
  GroundTruth truth;
  truth.sequence = "s";
  truth.object_name = "box";
  truth.object_mass_kg = 0.3;
  truth.friction_mu = 0.6;
  GroundTruthFrame frame;
  frame.index = 0;
  for (auto& tip : frame.tips_m) tip = Eigen::Vector3d(0, 0, 0.5);
  for (auto& px : frame.tips_px) px = Eigen::Vector2d(10, 10);
  truth.frames.push_back(frame);
  return groundTruthToJson(truth);
}

std::string rejectionOf(const nlohmann::json& j) {
  try {
    groundTruthFromJson(j, "gt.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(GroundTruth, JsonRoundTripKeepsTheObjectsProperties) {
  const GroundTruth back = groundTruthFromJson(smallTruth(), "gt.json");
  EXPECT_DOUBLE_EQ(back.object_mass_kg, 0.3);
  EXPECT_DOUBLE_EQ(back.friction_mu, 0.6);
  ASSERT_EQ(back.frames.size(), 1u);
  EXPECT_FALSE(back.frames[0].held);
}

TEST(GroundTruth, UnphysicalPropertiesAreRefusedWithTheirField) {
  nlohmann::json j = smallTruth();
  j["object"]["mass_kg"] = -1;
  EXPECT_NE(rejectionOf(j).find("gt.json: object.mass_kg"), std::string::npos) << rejectionOf(j);
  j = smallTruth();
  j["friction_mu"] = -3;
  EXPECT_NE(rejectionOf(j).find("gt.json: friction_mu"), std::string::npos) << rejectionOf(j);
  j = smallTruth();
  j["gravity_m_s2"] = {0, 1e9, 0};
  EXPECT_NE(rejectionOf(j).find("gt.json: gravity_m_s2"), std::string::npos) << rejectionOf(j);
  j = smallTruth();
  j["gravity_m_s2"] = {0, 9.81, 0};
  EXPECT_EQ(rejectionOf(j), "");
}

TEST(GroundTruth, FieldsOfTheWrongTypeAreNamed) {
  nlohmann::json j = smallTruth();
  j["object"]["mass_kg"] = "heavy";
  EXPECT_NE(rejectionOf(j).find("object: mass_kg"), std::string::npos) << rejectionOf(j);
  j = smallTruth();
  j["frames"][0]["held"] = "yes";
  EXPECT_NE(rejectionOf(j).find("frames[0]: held"), std::string::npos) << rejectionOf(j);
  j = smallTruth();
  j["frames"][0]["tips_px"][2] = "here";  // through nlohmann's accessors: named by the file
  EXPECT_NE(rejectionOf(j).find("gt.json"), std::string::npos) << rejectionOf(j);
}

}  // namespace
}  // namespace hoi
