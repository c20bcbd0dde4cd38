// Notes that every experiment table prints under its rows (compare and report share them): a
// planner that is not the paper's algorithm under its own name is labelled a hybrid wherever it
// appears, so a table row is never read as DMIA-PP or AIS-PP when it is not.
#pragma once

#include <string>

namespace dmiasim {

/// The note for a planner name; empty when the planner needs none.
std::string planner_note(const std::string& planner);

}  // namespace dmiasim
