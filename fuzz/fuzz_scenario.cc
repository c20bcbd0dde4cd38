// libFuzzer target: YAML scenario text -> load_scenario_text -> compile, as `dmiasim run` does.
// Relative map files resolve against tests/invalid, so inputs can name its maps/ files.
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "fuzz_common.h"
#include "model/model.h"
#include "planner/factory.h"
#include "scenario/loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const dmiasim::ScenarioSpec spec = dmiasim::load_scenario_text(
        dmiasim::fuzz::as_text(data, size), "fuzz.yaml", DMIASIM_SOURCE_DIR "/tests/invalid");
    (void)dmiasim::compile(spec);
  } catch (const dmiasim::InputError&) {
  }
  return 0;
}
