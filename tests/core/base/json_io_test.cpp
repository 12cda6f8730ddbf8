#include "base/json_io.h"

#include <gtest/gtest.h>

#include "core/test_support.h"
#include "base/error.h"

namespace hoi {
namespace {
namespace fs = std::filesystem;

TEST(JsonIo, AtomicWriteReplacesAndLeavesNoTemporary) {
  test::TempDir dir;
  const fs::path path = dir / "labels.json";
  writeJsonFileAtomically(path, {{"a", 1}});
  writeJsonFileAtomically(path, {{"a", 2}});
  EXPECT_EQ(readJsonFile(path)["a"], 2);
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1);
}

TEST(JsonIo, ReadErrorsNameTheFile) {
  test::TempDir dir;
  EXPECT_THROW(readJsonFile(dir / "absent.json"), InputError);
  test::writeTextFile(dir / "bad.json", "[1, 2");
  try {
    readJsonFile(dir / "bad.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos);
  }
}

TEST(JsonIo, MatrixRoundTripAndShapeErrors) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Random();
  EXPECT_TRUE(matrixFromJson(matrixToJson(m), "m").isApprox(m));
  EXPECT_THROW(matrixFromJson(nlohmann::json::array({1, 2, 3}), "m"), InputError);
  EXPECT_THROW(requireNumber(nlohmann::json{{"x", "no"}}, "x", "ctx"), InputError);
  EXPECT_THROW(requireInt(nlohmann::json{{"x", 1.5}}, "x", "ctx"), InputError);
}

}  // namespace
}  // namespace hoi
