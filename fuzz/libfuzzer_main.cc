// One fuzz target as a libFuzzer binary, chosen at compile time by SEMROAD_FUZZ_TARGET (a
// function of fuzz_targets.h; fuzz/CMakeLists.txt builds one binary per target).
#include "fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  semroad::fuzz::SEMROAD_FUZZ_TARGET(data, size);
  return 0;
}
