// The examples in scenarios/README.md load, so the format reference cannot drift from the loader.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "planner/factory.h"
#include "scenario/loader.h"

namespace dmiasim {
namespace {

std::vector<std::string> yaml_blocks() {
  std::ifstream in(std::string(DMIASIM_SOURCE_DIR) + "/scenarios/README.md");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  std::vector<std::string> blocks;
  const std::string open = "```yaml\n", close = "```";
  for (std::size_t at = text.find(open); at != std::string::npos; at = text.find(open, at)) {
    const std::size_t begin = at + open.size();
    const std::size_t end = text.find(close, begin);
    blocks.push_back(text.substr(begin, end - begin));
    at = end;
  }
  return blocks;
}

TEST(ScenarioReadme, ExamplesLoad) {
  const std::vector<std::string> blocks = yaml_blocks();
  ASSERT_EQ(blocks.size(), 2u);
  const ScenarioSpec full = load_scenario_text(blocks[0], "README.md", "");
  EXPECT_EQ(full.name, "corridor");
  EXPECT_EQ(full.obstacles.size(), 2u);
  EXPECT_EQ(full.obstacles[1].schedule[0].step, 20);  // at_s 2.0 with dt_s 0.1

  // The obstacle showcase, inside a lattice big enough for it.
  const std::string base = "lattice: {width: 12, height: 12}\nrobot: {start: [0, 0], goal: [11, 11]}\n";
  const ScenarioSpec kinds = load_scenario_text(base + blocks[1], "README.md", "");
  ASSERT_EQ(kinds.obstacles.size(), 7u);
  EXPECT_EQ(kinds.obstacles[5].motion, MotionKind::Crawler);
}

}  // namespace
}  // namespace dmiasim
