// libFuzzer target: MovingAI .map text -> parse_movingai_map.
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "fuzz_common.h"
#include "scenario/movingai.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)dmiasim::parse_movingai_map(dmiasim::fuzz::as_text(data, size), "fuzz.map");
  } catch (const dmiasim::InputError&) {
  }
  return 0;
}
