// A libFuzzer harness for one reader (HOI_FUZZ_READER, one executable each: fuzz_<reader>). An
// InputError is the clear error bad input must get; any other exception escapes and is reported as
// a crash, as are the sanitizers' findings, hangs (-timeout) and memory beyond -rss_limit_mb.
#include <cstddef>
#include <cstdint>

#include "base/error.h"
#include "fuzz/fuzzed_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    hoi::fuzz::readAs(HOI_FUZZ_READER, data, size);
  } catch (const hoi::InputError&) {
  }
  return 0;
}
