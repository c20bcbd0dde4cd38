// GPPC dynamic track (version 2): the .scen and .patch parsers, the patch replay, and
// `dmiasim scen` on a version-2 file with A* from scratch and one incremental D* Lite.
#include "scenario/gppc.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <unistd.h>

#include "app/scen_command.h"
#include "core/error.h"
#include "lattice/lattice.h"
#include "scenario/movingai.h"

namespace dmiasim {
namespace {

namespace fs = std::filesystem;

std::string movingai_dir() {
  if (const char* env = std::getenv("DMIASIM_MOVINGAI_DIR"); env && *env) return env;
  return DMIASIM_MOVINGAI_DIR_DEFAULT;
}

class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() / ("dmiasim_gppc_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

const char* kHeader = "version 2\nheight 3\nwidth 4\ncost 1 octile\npatch small.patch\ncommands\n";

// Patch 0: a 1x2 vertical wall; patch 1: one free cell (clears what patch 0 blocked).
const char* kPatches =
    "type patch\npatches 2\n"
    "patch 0\nheight 2\nwidth 1\nmap\n@\n@\n"
    "patch 1\nheight 1\nwidth 1\nmap\n.\n";

std::string scen_error(const std::string& text) {
  try {
    parse_gppc_scen(text, "d.scen");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string patch_error(const std::string& text) {
  try {
    parse_gppc_patches(text, "d.patch");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(GppcScen, ParsesHeaderAndCommandsWithCrlf) {
  const GppcScen s = parse_gppc_scen(
      "version 2\r\nheight 3\r\nwidth 4\r\ncost 1 octile\r\npatch small.patch\r\ncommands\r\n"
      "Q 0 0 0 3 2 4.41421356\r\n\r\nP 1 0 2 1\r\nQ 1 0 2 3 2 -1\r\n",
      "d.scen");
  EXPECT_EQ(s.width, 4);
  EXPECT_EQ(s.height, 3);
  EXPECT_EQ(s.patch_file, "small.patch");
  ASSERT_EQ(s.commands.size(), 3u);
  EXPECT_EQ(s.commands[0].kind, GppcCommand::Kind::Query);
  EXPECT_EQ(s.commands[0].start_file, (Cell{0, 0}));
  EXPECT_EQ(s.commands[0].goal_file, (Cell{3, 2}));
  EXPECT_DOUBLE_EQ(s.commands[0].cost, 4.41421356);
  EXPECT_EQ(s.commands[0].line, 7);
  EXPECT_EQ(s.commands[1].kind, GppcCommand::Kind::Patch);
  EXPECT_EQ(s.commands[1].bucket, 1);
  EXPECT_EQ(s.commands[1].patch_id, 0);
  EXPECT_EQ(s.commands[1].at_file, (Cell{2, 1}));
  EXPECT_EQ(s.commands[1].line, 9);
  EXPECT_DOUBLE_EQ(s.commands[2].cost, -1.0);
  EXPECT_TRUE(is_gppc_version2("\n version 2\nheight 3\n"));
  EXPECT_FALSE(is_gppc_version2("version 1\n"));
  EXPECT_FALSE(is_gppc_version2(""));
}

TEST(GppcScen, BadLinesNameLineAndColumn) {
  const std::string h = kHeader;
  EXPECT_EQ(scen_error(h + "X 1 2\n"), "d.scen:7:1: unknown command 'X'; commands are P (patch) and Q (query)");
  EXPECT_EQ(scen_error(h + "P 1 0 2\n"),
            "d.scen:7:8: expected 5 fields, found 4; a patch command is: P bucket patch_id x y");
  EXPECT_EQ(scen_error(h + "Q 0 0 0 3 2 1 9\n"),
            "d.scen:7:15: expected 7 fields, found 8; a query is: Q bucket start_x start_y goal_x goal_y cost");
  EXPECT_EQ(scen_error(h + "Q 0 0 z 3 2 1\n"),
            "d.scen:7:7: start y 'z' is not a whole number >= 0; a query is: Q bucket start_x start_y goal_x goal_y "
            "cost");
  EXPECT_EQ(scen_error(h + "Q 0 0 0 4 2 1\n"),
            "d.scen:7:9: the goal lies outside the map's 4x3 cells; a query is: Q bucket start_x start_y goal_x goal_y "
            "cost");
  for (const std::string cost : {"nan", "inf", "-inf", "infinity", "NAN"}) {  // never a match, so an error
    EXPECT_EQ(scen_error(h + "Q 0 0 0 3 2 " + cost + "\n"),
              "d.scen:7:13: cost '" + cost + "' is not a number >= 0 or -1; a query is: Q bucket start_x start_y goal_x goal_y cost");
  }
  EXPECT_EQ(scen_error(h + "Q 0 0 0 3 2 -2\n"),
            "d.scen:7:13: cost '-2' is not a number >= 0 or -1; a query is: Q bucket start_x start_y goal_x goal_y cost");
  EXPECT_EQ(scen_error("version 2\nheight 3\nwidth 4\ncost 2 manhattan\n"),
            "d.scen:4:6: unsupported cost line; only 'cost 1 octile' (8-connected, diagonal sqrt 2) is supported");
  EXPECT_NE(scen_error("version 2\nwidth 4\n").find("d.scen:2:1: expected 'height', found 'width'"), std::string::npos);
  EXPECT_NE(scen_error("version 2\nheight 3\n").find("d.scen:3: the file ends before 'width'"), std::string::npos);
}

TEST(GppcPatch, ParsesBlocksInFileOrder) {
  const std::vector<GppcPatch> p = parse_gppc_patches(
      "type patch\npatches 2\npatch 0\nheight 2\nwidth 3\nmap\n@.@\n..@\npatch 1\nheight 1\nwidth 1\nmap\n.\n",
      "d.patch");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].width, 3);
  EXPECT_EQ(p[0].height, 2);
  EXPECT_EQ(p[0].blocked, (std::vector<std::uint8_t>{1, 0, 1, 0, 0, 1}));  // top row first
  EXPECT_EQ(p[1].blocked, (std::vector<std::uint8_t>{0}));
}

TEST(GppcPatch, BadFilesNameLineAndColumn) {
  EXPECT_NE(patch_error("type map\n").find("d.patch:1:1: expected 'type patch'"), std::string::npos);
  EXPECT_EQ(patch_error("type patch\npatches 1\npatch 1\n"),
            "d.patch:3:7: patch 1 where patch 0 was expected; number the patches 0, 1, 2, ... in order");
  EXPECT_EQ(patch_error("type patch\npatches 1\npatch 0\nheight 2\nwidth 2\nmap\n@.\n"),
            "d.patch:8: patch 0 ends after 1 of 2 rows; add the missing rows or fix its 'height'");
  EXPECT_EQ(patch_error("type patch\npatches 1\npatch 0\nheight 1\nwidth 2\nmap\n@\n"),
            "d.patch:7:2: patch 0 row 1 has 1 characters, expected 2; fix the row or the patch's 'width'");
  EXPECT_EQ(patch_error("type patch\npatches 1\npatch 0\nheight 1\nwidth 2\nmap\n@x\n"),
            "d.patch:7:2: bad patch character 'x'; passable cells are . G S, blocked cells are @ O T W");
  EXPECT_EQ(patch_error("type patch\npatches 1\npatch 0\nheight 1\nwidth 1\nmap\n@\nextra\n"),
            "d.patch:8:1: text after the last of 1 patches; fix 'patches N' or remove it");
}

TEST(GppcPatch, CommandsAreCheckedAgainstPatchesAndMap) {
  const std::vector<GppcPatch> p = parse_gppc_patches(kPatches, "d.patch");
  auto check = [&](const std::string& cmd) -> std::string {
    try {
      check_gppc_commands(parse_gppc_scen(std::string(kHeader) + cmd, "d.scen"), p, "d.scen");
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(check("P 0 0 3 1\n"), "no error");
  EXPECT_EQ(check("P 0 2 0 0\n"), "d.scen:7: patch 2 does not exist (the patch file has 2); use a patch id in 0..1");
  EXPECT_EQ(check("P 0 0 3 2\n"),
            "d.scen:7: patch 0 (1x2) at (3,2) does not fit the 4x3 map; move the patch inside the map");
}

TEST(GppcPatch, ApplyFlipsRowsSoYGrowsUp) {
  const std::vector<GppcPatch> p = parse_gppc_patches(
      "type patch\npatches 1\npatch 0\nheight 2\nwidth 2\nmap\n@.\n.@\n", "d.patch");
  Lattice lat(4, 3, 1.0);
  lat.set_static({2, 2}, true);  // file (2,0): the patch's '.' there clears it
  apply_patch(lat, p[0], {1, 0});
  // File rows 0 and 1 are lattice rows 2 and 1.
  EXPECT_TRUE(lat.is_static({1, 2}));
  EXPECT_FALSE(lat.is_static({2, 2}));
  EXPECT_FALSE(lat.is_static({1, 1}));
  EXPECT_TRUE(lat.is_static({2, 1}));
  int blocked = 0;
  for (int i = 0; i < lat.size(); ++i) blocked += lat.is_static(i) ? 1 : 0;
  EXPECT_EQ(blocked, 2);
  EXPECT_EQ(to_lattice({2, 1}, 3), (Cell{2, 1}));
}

// A 4x3 map, all passable, then a wall at file column 2 rows 0-1 (the top two rows), then the
// wall's top cell cleared again. Costs by hand (octile, no corner cutting):
//   (0,0) -> (3,0) on the empty map: 3. With the wall, the route goes round its bottom end; the
//   diagonals (1,1)-(2,2) and (2,2)-(3,1) would cut the wall's corner (2,1), so only one diagonal
//   is left: (0,0)(1,1)(1,2)(2,2)(3,2)(3,1)(3,0) = sqrt2 + 5.
//   (0,0) -> (3,0) with only file (2,1) blocked: straight along the top row again, 3.
//   (1,1) -> (3,1) round file (2,1): every diagonal past it cuts its corner, so 4 straight moves.
std::string synthetic_scen(double second_cost) {
  return std::string(kHeader) +
         "Q 0 0 0 3 0 3\n"
         "P 1 0 2 0\n"
         "Q 1 0 0 3 0 " + std::to_string(second_cost) + "\n"
         "Q 1 3 0 0 0 6.41421356\n"
         "Q 1 2 0 2 0 -1\n"  // the wall's own cell: blocked start and goal, no path
         "P 2 1 2 0\n"
         "Q 2 0 0 3 0 3\n"
         "Q 2 1 1 3 1 4\n";  // around file (2,1): (1,1)(2,0)(3,1) would cut its corners
}

TEST(GppcScenCommand, SyntheticFileHasNoMismatchesWithBothPlanners) {
  TempDir dir("ok");
  dir.write("small.patch", kPatches);
  const std::string scen = dir.write("small.scen", synthetic_scen(6.41421356));
  for (const char* planner : {"astar", "dstar-lite", "both"}) {
    std::ostringstream out, err;
    EXPECT_EQ(run_scen_command(scen, "", planner, out, err), 0) << planner << "\n" << out.str() << err.str();
    EXPECT_NE(out.str().find("small.scen: 2 patches replayed on a 4x3 map"), std::string::npos) << out.str();
    EXPECT_NE(out.str().find("small.scen: 6 queries, 0 mismatches, "), std::string::npos) << out.str();
    EXPECT_EQ(err.str(), "");
  }
  // The default on a version-2 file is both planners.
  std::ostringstream out, err;
  EXPECT_EQ(run_scen_command(scen, "", out, err), 0) << out.str() << err.str();
  EXPECT_NE(out.str().find(" with astar, "), std::string::npos) << out.str();
  EXPECT_NE(out.str().find(" with dstar-lite, "), std::string::npos) << out.str();
}

TEST(GppcScenCommand, WrongCostIsExitOneForEachPlanner) {
  TempDir dir("wrong");
  dir.write("small.patch", kPatches);
  const std::string scen = dir.write("small.scen", synthetic_scen(4.0));
  std::ostringstream out, err;
  EXPECT_EQ(run_scen_command(scen, "", "both", out, err), 1);
  EXPECT_NE(out.str().find("small.scen:9: start (0,0) goal (3,0): expected 4.00000000, got 6.41421356 (astar)"),
            std::string::npos)
      << out.str();
  EXPECT_NE(out.str().find("expected 4.00000000, got 6.41421356 (dstar-lite)"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("small.scen: 6 queries, 1 mismatches, "), std::string::npos) << out.str();
}

TEST(GppcScenCommand, BadInputIsExitTwo) {
  TempDir dir("bad");
  const std::string scen = dir.write("small.scen", synthetic_scen(6.41421356));
  std::ostringstream out, err;
  EXPECT_EQ(run_scen_command(scen, "", "both", out, err), 2);  // no patch file
  EXPECT_NE(err.str().find("patch file 'small.patch' not found"), std::string::npos) << err.str();
  dir.write("small.patch", kPatches);
  std::ostringstream out2, err2;
  EXPECT_EQ(run_scen_command(scen, "", "dijkstra", out2, err2), 2);
  EXPECT_NE(err2.str().find("unknown planner 'dijkstra'"), std::string::npos) << err2.str();
}

// The shared GPPC file. DMIASIM_GPPC_QUERIES=N runs only the commands up to the N-th query
// (the CLI always runs all); the default is all 2000, which takes a few seconds in Release.
TEST(GppcScenCommand, SharedDynamicFileHasNoMismatches) {
  const fs::path folder = fs::path(movingai_dir()) / "gppc-dynamic";
  const fs::path scen = folder / "dao_arena2.scen";
  if (!fs::is_regular_file(scen)) GTEST_SKIP() << "GPPC dynamic data not found in " << folder.string();
  std::string path = scen.string();
  TempDir dir("shared");
  if (const char* env = std::getenv("DMIASIM_GPPC_QUERIES"); env && *env) {
    const long limit = std::strtol(env, nullptr, 10);
    std::ifstream in(scen);
    std::ostringstream prefix;
    std::string line;
    long queries = 0;
    while (queries < limit && std::getline(in, line)) {
      prefix << line << "\n";
      if (!line.empty() && line[0] == 'Q') ++queries;
    }
    fs::copy_file(folder / "dao_arena2.patch", dir.path() / "dao_arena2.patch");
    path = dir.write("dao_arena2.scen", prefix.str());
    std::cout << "running the first " << queries << " queries only (DMIASIM_GPPC_QUERIES)\n";
  }
  std::ostringstream out, err;
  EXPECT_EQ(run_scen_command(path, "", "both", out, err), 0) << out.str() << err.str();
  EXPECT_NE(out.str().find(" 0 mismatches, "), std::string::npos) << out.str();
  EXPECT_EQ(out.str().find(" mismatches, "), out.str().find(" 0 mismatches, ") + 2) << out.str();
  EXPECT_EQ(out.str().rfind(" mismatches, "), out.str().rfind(" 0 mismatches, ") + 2) << out.str();
  std::cout << out.str();
}

}  // namespace
}  // namespace dmiasim
