// The docs tables of the planners, printed from the registry (`dmiasim planners --markdown`): the
// checked-in copies in scenarios/README.md and README.md sit between
// `<!-- planners:NAME -->` and `<!-- planners:end -->`, and a test fails when one differs.
#pragma once

#include <string>
#include <vector>

namespace dmiasim {

/// The names of the tables, in the order `dmiasim planners --markdown` prints them:
/// "planners" (each planner: its section, what it reads, its note), "section" (the keys of
/// `planner:`), "parameters" (every key of every planner's own section).
std::vector<std::string> planner_table_names();

/// One table as Markdown, ending in a newline; throws std::invalid_argument for an unknown name.
std::string planner_table_markdown(const std::string& table);

/// The planners one line each, for `dmiasim planners` without --markdown.
std::string planner_list_text();

}  // namespace dmiasim
