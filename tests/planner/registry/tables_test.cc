// The docs tables of the planners are the registry's own (`dmiasim planners --markdown`): every
// checked-in copy between `<!-- planners:NAME -->` and `<!-- planners:end -->` must equal what
// planner_table_markdown(NAME) prints, so a new planner or key cannot leave the docs behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "planner/factory.h"
#include "planner/tables.h"

namespace dmiasim {
namespace {

std::string read(const std::string& rel) {
  std::ifstream in(std::string(DMIASIM_SOURCE_DIR) + "/" + rel);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

struct Block {
  std::string name, text;
};

std::vector<Block> blocks(const std::string& text) {
  std::vector<Block> out;
  const std::string open = "<!-- planners:", end = "<!-- planners:end -->";
  for (std::size_t at = text.find(open); at != std::string::npos; at = text.find(open, at)) {
    const std::size_t name_end = text.find(" -->\n", at);
    const std::string name = text.substr(at + open.size(), name_end - at - open.size());
    if (name == "end") {
      at = name_end;
      continue;
    }
    const std::size_t begin = name_end + 5;
    const std::size_t stop = text.find(end, begin);
    out.push_back({name, stop == std::string::npos ? std::string() : text.substr(begin, stop - begin)});
    at = begin;
  }
  return out;
}

TEST(PlannerTables, TheCheckedInCopiesAreWhatTheRegistryPrints) {
  std::vector<std::string> seen;
  for (const char* file : {"scenarios/README.md", "README.md"}) {
    const std::string text = read(file);
    ASSERT_FALSE(text.empty()) << file;
    for (const Block& b : blocks(text)) {
      seen.push_back(b.name);
      EXPECT_EQ(b.text, planner_table_markdown(b.name))
          << file << ": the table '" << b.name << "' differs from the registry's; replace it with the output of "
          << "`dmiasim planners --markdown --table " << b.name << "`";
    }
  }
  // Every table the registry prints has a copy in the docs.
  for (const std::string& name : planner_table_names()) {
    EXPECT_NE(std::find(seen.begin(), seen.end(), name), seen.end()) << "no copy of the table '" << name << "'";
  }
}

TEST(PlannerTables, AKeyOrPlannerChangeShowsInTheTables) {
  // The parameters table lists every key of every section with its default; the planners table
  // every planner, a registered one too.
  const std::string params = planner_table_markdown("parameters");
  for (const std::string& name : planner_names()) {
    if (const std::optional<SectionSchema> s = planner_section(name)) {
      for (const ParamKey& k : s->keys) EXPECT_NE(params.find("| `" + k.name + "` |"), std::string::npos) << k.name;
    }
  }
  EXPECT_EQ(planner_table_markdown("planners").find("`tables-probe`"), std::string::npos);
  register_planner("tables-probe",
                   [](const PlannerSpec&, std::uint64_t) -> std::unique_ptr<Planner> { return nullptr; });
  EXPECT_NE(planner_table_markdown("planners").find("| `tables-probe` | none | `planner.tables-probe` |"),
            std::string::npos);
  EXPECT_TRUE(unregister_planner("tables-probe"));
  EXPECT_THROW((void)planner_table_markdown("nope"), std::invalid_argument);
}

}  // namespace
}  // namespace dmiasim
