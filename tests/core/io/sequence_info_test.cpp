#include "io/sequence_info.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/test_support.h"
#include "base/error.h"

namespace hoi {
namespace {

TEST(SequenceInfo, JsonRoundTripKeepsEverything) {
  const SequenceInfo info = test::smallSequenceInfo(true);
  const nlohmann::json j = sequenceInfoToJson(info);
  EXPECT_EQ(j["format"], kSequenceFormatTag);
  const SequenceInfo back = sequenceInfoFromJson(j, "test");
  EXPECT_EQ(back.cameras.depth.width, info.cameras.depth.width);
  EXPECT_DOUBLE_EQ(back.cameras.color->fx, info.cameras.color->fx);
  EXPECT_TRUE(back.cameras.depth_to_color.isApprox(info.cameras.depth_to_color));
  EXPECT_DOUBLE_EQ(back.depth_scale_m, 0.001);
}

TEST(SequenceInfo, WrongFormatTagIsNamed) {
  nlohmann::json j = sequenceInfoToJson(test::smallSequenceInfo(false));
  j["format"] = "something-else/9";
  try {
    sequenceInfoFromJson(j, "seq/sequence.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "seq/sequence.json: format");
  }
}

TEST(SequenceInfo, BadValuesAreNamed) {
  nlohmann::json j = sequenceInfoToJson(test::smallSequenceInfo(true));
  j["fps"] = -3;
  EXPECT_THROW(sequenceInfoFromJson(j, "s"), InputError);
  j = sequenceInfoToJson(test::smallSequenceInfo(true));
  j["depth"]["fx"] = "fast";
  try {
    sequenceInfoFromJson(j, "s");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fx"), std::string::npos);
  }
  j = sequenceInfoToJson(test::smallSequenceInfo(true));
  j["depth_to_color"][0][0] = 3.0;
  EXPECT_THROW(sequenceInfoFromJson(j, "s"), InputError);
  j = sequenceInfoToJson(test::smallSequenceInfo(true));
  j["color"]["format"] = "bmp";
  EXPECT_THROW(sequenceInfoFromJson(j, "s"), InputError);
}

TEST(SequenceInfo, AFieldOfTheWrongTypeIsNamedNeverAnInternalError) {
  nlohmann::json j = sequenceInfoToJson(test::smallSequenceInfo(true));
  j["color"]["format"] = 5;
  try {
    sequenceInfoFromJson(j, "seq/sequence.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "seq/sequence.json: color: format");
    EXPECT_NE(std::string(e.what()).find("must be a string"), std::string::npos) << e.what();
  }
  j = sequenceInfoToJson(test::smallSequenceInfo(true));
  j["depth_to_color"][1] = "row";  // reached through nlohmann's own accessors: named by the file
  try {
    sequenceInfoFromJson(j, "seq/sequence.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("seq/sequence.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hoi
