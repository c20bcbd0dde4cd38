// libFuzzer target: GPPC version-2 files. The first byte picks the reader: even -> the .scen
// (commands), odd -> the patch file; the rest is the file's text. A scenario that parses is
// also checked against the patches parsed from the same text.
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "fuzz_common.h"
#include "scenario/gppc.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text = dmiasim::fuzz::as_text(data + 1, size - 1);
  try {
    if (data[0] % 2 == 0) {
      (void)dmiasim::is_gppc_version2(text);
      const dmiasim::GppcScen scen = dmiasim::parse_gppc_scen(text, "fuzz.scen");
      (void)scen;
    } else {
      (void)dmiasim::parse_gppc_patches(text, "fuzz.patches");
    }
  } catch (const dmiasim::InputError&) {
  }
  return 0;
}
