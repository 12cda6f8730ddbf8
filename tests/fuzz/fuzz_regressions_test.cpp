// Every input the fuzzers start from (tests/fuzz/seeds) and every one that once crashed a reader
// (tests/fuzz/regressions), read by the ordinary test build: each is read or refused with an
// InputError, never anything else.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "base/error.h"
#include "fuzz/fuzzed_readers.h"

namespace hoi {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> inputsOf(const fs::path& folder) {
  std::vector<fs::path> files;
  if (fs::is_directory(folder))
    for (const auto& entry : fs::directory_iterator(folder))
      if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string outcomeOf(const std::string& reader, const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    fuzz::readAs(reader, reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    return "read";
  } catch (const InputError&) {
    return "refused";
  } catch (const std::exception& e) {
    return std::string("escaped: ") + e.what();
  }
}

const fs::path kFuzzDir = fs::path(HOI_SOURCE_DIR) / "tests" / "fuzz";

TEST(FuzzRegressions, EveryReaderHasSeedsThatItReads) {
  for (const std::string& reader : fuzz::fuzzedReaders()) {
    const std::vector<fs::path> seeds = inputsOf(kFuzzDir / "seeds" / reader);
    EXPECT_FALSE(seeds.empty()) << reader << " has no seed in tests/fuzz/seeds/" << reader;
    for (const fs::path& seed : seeds) EXPECT_EQ(outcomeOf(reader, seed), "read") << seed;
  }
}

TEST(FuzzRegressions, EveryInputThatOnceCrashedAReaderIsNowAClearError) {
  for (const std::string& reader : fuzz::fuzzedReaders())
    for (const fs::path& input : inputsOf(kFuzzDir / "regressions" / reader)) {
      const std::string outcome = outcomeOf(reader, input);
      EXPECT_TRUE(outcome == "read" || outcome == "refused") << input << ": " << outcome;
    }
}

}  // namespace
}  // namespace hoi
