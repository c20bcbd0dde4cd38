// MovingAI / GPPC benchmark formats: .map grids and version-1 .scen query lists.
// MovingAI counts y from the top row; GridMap stores rows bottom-up (y up, as the lattice does):
// file row r becomes lattice row height-1-r. Queries keep the file's coordinates (y down) and
// convert with to_lattice().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/cell.h"

namespace dmiasim {

struct GridMap {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> blocked;  ///< width*height, row-major from the bottom row (y up)
};

/// Reads a MovingAI .map file ("type octile", height, width, "map", rows). Passable: . G S;
/// blocked: @ O T W. Accepts CRLF. Throws InputError with file:line:col on a bad file.
GridMap load_movingai_map(const std::string& path);
GridMap parse_movingai_map(const std::string& text, const std::string& file_name);

struct ScenQuery {
  int bucket = 0;
  std::string map_name;
  int map_width = 0, map_height = 0;
  Cell start_file, goal_file;  ///< in the file's coordinates (y down from the top row)
  double optimal_length = 0.0;
  int line = 0;  ///< 1-based line in the .scen file
};

struct ScenFile {
  int version = 1;
  std::vector<ScenQuery> queries;
};

/// Reads a version-1 .scen file (9 tab- or space-separated fields per line). A version-2
/// (GPPC dynamic) file throws InputError saying so. Accepts CRLF.
ScenFile load_movingai_scen(const std::string& path);

/// File coordinates (y down) -> lattice cell (y up) on a map of `height` rows.
inline Cell to_lattice(Cell file_cell, int height) { return {file_cell.x, height - 1 - file_cell.y}; }

}  // namespace dmiasim
