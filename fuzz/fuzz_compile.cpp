// The libFuzzer target over the whole front of the compiler: reader, includes,
// checks, reduction and Rex lowering, then the evaluator on the result. The body
// and the invariants it checks are in fuzz_harness.h (shared with the replay of
// tests/fuzz/regressions/). Built only with -DGAPPS_FUZZ=ON and clang; run by
// tests/fuzz/run.sh (`make fuzz`, `make test-fuzz`).
#include <cstddef>
#include <cstdint>

#include "fuzz_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return gapps::fuzz::runOne(data, size);
}
