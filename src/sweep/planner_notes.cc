#include "sweep/planner_notes.h"

namespace dmiasim {

std::string planner_note(const std::string& planner) {
  if (planner == "dmia-repair") {
    return "dmia-repair is a hybrid, not the paper's DMIA-PP: its danger mutation joins the cut points by an exact "
           "local A* repair, it widens R while a wider round pays, and it may fall back to a global search";
  }
  return "";
}

}  // namespace dmiasim
