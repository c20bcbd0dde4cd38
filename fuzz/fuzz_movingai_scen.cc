// libFuzzer target: MovingAI version-1 .scen file -> load_movingai_scen (it reads only files, so
// the input goes through a scratch file).
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "fuzz_common.h"
#include "scenario/movingai.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = dmiasim::fuzz::scratch_file(".scen", data, size);
  try {
    (void)dmiasim::load_movingai_scen(path);
  } catch (const dmiasim::InputError&) {
  }
  return 0;
}
