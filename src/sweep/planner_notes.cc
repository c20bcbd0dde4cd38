#include "sweep/planner_notes.h"

namespace dmiasim {

std::string planner_note(const std::string& planner) {
  if (planner == "dmia-repair") {
    return "dmia-repair is a hybrid, not the paper's DMIA-PP: its first plan is one exact A* search, its danger "
           "mutation joins the cut points by an exact local A* repair, each replan then splices the best detour "
           "through danger areas of 2R, 4R, ... up to splice_radius (auto: a quarter of the lattice, at least max_radius) by one local A* each, and it may fall back to a "
           "global search";
  }
  return "";
}

}  // namespace dmiasim
