// libFuzzer target: YAML scenario text -> load -> compile -> simulate up to 300 steps, as
// `dmiasim run` does it but without writing files. The physics and the rasteriser are where
// values past float range crash (issue 11), which fuzz_scenario (load and compile only) never
// reaches. The planner is A* (the fastest exact planner) so an input costs milliseconds; lattices
// above 65,536 cells are compiled but not simulated, to stay far inside libFuzzer's timeout.
#include <cstddef>
#include <cstdint>
#include <memory>

#include "core/error.h"
#include "fuzz_common.h"
#include "model/model.h"
#include "planner/factory.h"
#include "scenario/loader.h"
#include "sim/simulation.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const dmiasim::Overrides overrides = {{"max_steps", "300"}, {"planner.algorithm", "astar"}};
    const dmiasim::ScenarioSpec spec = dmiasim::load_scenario_text(
        dmiasim::fuzz::as_text(data, size), "fuzz.yaml", DMIASIM_SOURCE_DIR "/tests/invalid", overrides);
    const dmiasim::Model model = dmiasim::compile(spec);
    if (static_cast<long long>(spec.width) * spec.height > 65536) return 0;
    std::unique_ptr<dmiasim::Planner> planner = dmiasim::make_scenario_planner(model);
    if (!planner) return 0;
    dmiasim::Simulation sim(model, std::move(planner));
    sim.run();
  } catch (const dmiasim::InputError&) {
  }
  return 0;
}
