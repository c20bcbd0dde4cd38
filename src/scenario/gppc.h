// GPPC dynamic track files: the version-2 .scen (a header, then P and Q commands in order) and
// its .patch file (numbered rectangles of '@' and '.'). The map starts all passable; each P
// overwrites a rectangle, each Q asks for the optimal octile cost on the map as it is then.
// Coordinates stay in the file's frame (x right, y down from the top row) until apply_patch()
// and to_lattice() (scenario/movingai.h) flip them into the lattice's y-up frame.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/cell.h"

namespace dmiasim {

class Lattice;

/// One rectangle of the .patch file. blocked is h*w, row-major, top row first (file order).
struct GppcPatch {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> blocked;
  int line = 0;  ///< 1-based line of its `patch i` header
};

struct GppcCommand {
  enum class Kind { Patch, Query };
  Kind kind = Kind::Query;
  int bucket = 0;
  int patch_id = 0;      ///< Patch: index into the patch file
  Cell at_file;          ///< Patch: the rectangle's top-left cell (file coordinates, y down)
  Cell start_file, goal_file;  ///< Query: file coordinates (y down)
  double cost = 0.0;     ///< Query: the stored optimal octile cost; -1 = no path
  int line = 0;          ///< 1-based line in the .scen file
};

struct GppcScen {
  int width = 0, height = 0;  ///< cells
  std::string patch_file;     ///< as written after `patch`
  std::vector<GppcCommand> commands;
};

/// True when the first non-blank line of `text` is `version 2` (or `version 2.0`).
bool is_gppc_version2(const std::string& text);

/// Parses a version-2 .scen. Throws InputError with file:line:col on a bad header or command
/// (unknown command, wrong field count, a query cell outside the map). Accepts CRLF.
GppcScen parse_gppc_scen(const std::string& text, const std::string& file_name);
GppcScen load_gppc_scen(const std::string& path);

/// Parses a .patch file (`type patch`, `patches N`, then N blocks `patch i`, `height h`,
/// `width w`, `map`, h rows of '@'/'.'). Patches must be numbered 0..N-1 in order.
std::vector<GppcPatch> parse_gppc_patches(const std::string& text, const std::string& file_name);
std::vector<GppcPatch> load_gppc_patches(const std::string& path);

/// Checks every P command against the patches (known id, rectangle inside the map); throws
/// InputError naming the .scen line and column otherwise.
void check_gppc_commands(const GppcScen& scen, const std::vector<GppcPatch>& patches,
                         const std::string& scen_file);

/// Writes `patch` onto `lat` as static cells (both its '@' and '.' cells) with its top-left at
/// `top_left_file` in file coordinates; the lattice is the map's height, y up. The rectangle
/// must lie inside the lattice (check_gppc_commands).
void apply_patch(Lattice& lat, const GppcPatch& patch, Cell top_left_file);

}  // namespace dmiasim
