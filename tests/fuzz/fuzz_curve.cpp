// libFuzzer target: curve reader (see fuzz_bodies.hpp; run with run_fuzz.sh).
#include "fuzz_bodies.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  multinav::fuzz::curve_one(data, size);
  return 0;
}
