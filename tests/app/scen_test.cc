#include "app/scen_command.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"
#include "scenario/movingai.h"

namespace dmiasim {
namespace {

namespace fs = std::filesystem;

std::string movingai_dir() {
  if (const char* env = std::getenv("DMIASIM_MOVINGAI_DIR"); env && *env) return env;
  return DMIASIM_MOVINGAI_DIR_DEFAULT;
}

// A fresh folder per test under the system temp dir, removed at the end.
class TempDir {
 public:
  explicit TempDir(const std::string& name) : path_(fs::temp_directory_path() / ("dmiasim_scen_" + name)) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string map_error(const std::string& text) {
  try {
    parse_movingai_map(text, "t.map");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// ---- .map parser ----

TEST(MovingAiMap, RowsAreFlippedSoYGrowsUp) {
  const GridMap g = parse_movingai_map("type octile\nheight 2\nwidth 3\nmap\n@..\n..T\n", "t.map");
  EXPECT_EQ(g.width, 3);
  EXPECT_EQ(g.height, 2);
  // Bottom row (file row 2) first: "..T", then the top row "@..".
  EXPECT_EQ(g.blocked, (std::vector<std::uint8_t>{0, 0, 1, 1, 0, 0}));
  EXPECT_EQ(to_lattice({0, 0}, 2), (Cell{0, 1}));
  EXPECT_EQ(to_lattice({2, 1}, 2), (Cell{2, 0}));
}

TEST(MovingAiMap, AcceptsCrlfAndAllCellLetters) {
  const GridMap g = parse_movingai_map("type octile\r\nheight 1\r\nwidth 7\r\nmap\r\n.GS@OTW\r\n", "t.map");
  EXPECT_EQ(g.blocked, (std::vector<std::uint8_t>{0, 0, 0, 1, 1, 1, 1}));
}

TEST(MovingAiMap, BadFilesNameLineAndColumn) {
  EXPECT_EQ(map_error("type octile\nheight x\nwidth 2\nmap\n..\n"),
            "t.map:2:8: height 'x' is not a whole number in 1..32768; a MovingAI map starts with "
            "'type octile', 'height H', 'width W', 'map'");
  EXPECT_EQ(map_error("type octile\nheigth 2\n"),
            "t.map:2:1: unknown header line 'heigth'; a MovingAI map starts with 'type octile', "
            "'height H', 'width W', 'map'");
  EXPECT_EQ(map_error("type octile\nheight 1\nmap\n..\n"),
            "t.map:3:1: the header lacks 'width'; a MovingAI map starts with 'type octile', "
            "'height H', 'width W', 'map'");
  EXPECT_EQ(map_error("type octile\nheight 2\nwidth 3\nmap\n...\n..\n"),
            "t.map:6:3: map row 2 has 2 characters, expected 3; the row is short: fix the row or 'width'");
  EXPECT_EQ(map_error("type octile\nheight 2\nwidth 3\nmap\n....\n...\n"),
            "t.map:5:4: map row 1 has 4 characters, expected 3; the row is long: fix the row or 'width'");
  EXPECT_EQ(map_error("type octile\nheight 2\nwidth 3\nmap\n.#.\n...\n"),
            "t.map:5:2: bad map character '#'; passable cells are . G S, blocked cells are @ O T W");
  EXPECT_EQ(map_error("type octile\nheight 3\nwidth 3\nmap\n...\n...\n"),
            "t.map:7: the file ends after 2 of 3 map rows; add the missing rows or fix 'height'");
  EXPECT_EQ(map_error("type octile\nheight 3\nwidth 3\n"),
            "t.map:4: the file ends inside the header (no 'map' line); a MovingAI map starts with "
            "'type octile', 'height H', 'width W', 'map'");
  EXPECT_EQ(map_error("type octile\nheight 1\nwidth 3\nmap\n...\n...\n"),
            "t.map:6:1: more map rows than 'height' 1; remove the extra rows or fix 'height'");
}

// The side limit (text::kMaxGridSide, 32768) is inclusive: one row of 32768 cells loads, 32769 is
// refused at the header.
TEST(MovingAiMap, SideLimitIsInclusive) {
  const GridMap g = parse_movingai_map("type octile\nheight 1\nwidth 32768\nmap\n" + std::string(32768, '.') + "\n", "t.map");
  EXPECT_EQ(g.width, 32768);
  EXPECT_EQ(map_error("type octile\nheight 1\nwidth 32769\nmap\n" + std::string(32769, '.') + "\n"),
            "t.map:3:7: width '32769' is not a whole number in 1..32768; a MovingAI map starts with "
            "'type octile', 'height H', 'width W', 'map'");
}

TEST(MovingAiMap, MissingFileIsInputError) {
  EXPECT_THROW(load_movingai_map("/nonexistent-dmiasim/x.map"), InputError);
}

// ---- .scen parser ----

TEST(MovingAiScen, ParsesTabsSpacesAndCrlf) {
  TempDir dir("parse");
  const std::string p = dir.write("a.scen",
                                  "version 1.0\r\n0\tm.map\t3\t2\t0\t0\t2\t1\t2.41421356\r\n\r\n"
                                  "1 m.map 3 2   2 1 0 0  2.5\r\n");
  const ScenFile s = load_movingai_scen(p);
  ASSERT_EQ(s.queries.size(), 2u);
  const ScenQuery& q = s.queries[1];
  EXPECT_EQ(q.bucket, 1);
  EXPECT_EQ(q.map_name, "m.map");
  EXPECT_EQ(q.map_width, 3);
  EXPECT_EQ(q.map_height, 2);
  EXPECT_EQ(q.start_file, (Cell{2, 1}));
  EXPECT_EQ(q.goal_file, (Cell{0, 0}));
  EXPECT_DOUBLE_EQ(q.optimal_length, 2.5);
  EXPECT_EQ(q.line, 4);
  EXPECT_DOUBLE_EQ(s.queries[0].optimal_length, 2.41421356);
}

TEST(MovingAiScen, BadLinesAndVersions) {
  TempDir dir("bad");
  auto error_of = [&](const std::string& text) -> std::string {
    const std::string p = dir.write("b.scen", text);
    try {
      load_movingai_scen(p);
    } catch (const InputError& e) {
      std::string msg = e.what();
      return msg.substr(msg.find("b.scen"));
    }
    return "no error";
  };
  EXPECT_EQ(error_of("version 1\n0\tm.map\t3\t2\t0\t0\t2\t1\n"),
            "b.scen:2:20: expected 9 fields, found 8; each line is: bucket map width height start_x start_y "
            "goal_x goal_y optimal_length");
  EXPECT_EQ(error_of("version 1\n0 m.map 3 2 0 zz 2 1 3\n"),
            "b.scen:2:15: start y 'zz' is not a whole number >= 0; each line is: bucket map width height "
            "start_x start_y goal_x goal_y optimal_length");
  EXPECT_EQ(error_of("version 1\n0 m.map 3 2 0 0 3 1 3\n"),
            "b.scen:2:17: the goal lies outside the map's 3x2 cells; each line is: bucket map width height "
            "start_x start_y goal_x goal_y optimal_length");
  EXPECT_EQ(error_of("version 2\nheight 3\n"),
            "b.scen:1:9: version 2 (GPPC dynamic) scenario where a version 1 file was expected; read it with "
            "load_gppc_scen / `dmiasim scen`, which replays its patch file");
  EXPECT_EQ(error_of("version 7\n"), "b.scen:1:9: unsupported scenario version '7'; use a version 1 scenario file");
  // The version line is required: an empty or cut-off file is not "0 queries".
  EXPECT_EQ(error_of(""), "b.scen:1:1: no 'version' line (the file has no content); a MovingAI scenario file "
                          "starts with 'version 1', then one query per line");
  EXPECT_EQ(error_of("\n  \n\n"), "b.scen:3:1: no 'version' line (the file has no content); a MovingAI scenario file "
                                  "starts with 'version 1', then one query per line");
  EXPECT_EQ(error_of("\n0 m.map 3 2 0 0 2 1 3\n"),
            "b.scen:2:1: expected the 'version' line first, found '0'; a MovingAI scenario file starts with 'version 1'");
}

TEST(MovingAiScen, TheCommandRefusesAFileWithoutAVersionLine) {
  TempDir dir("noversion");
  for (const std::string& text : {std::string(""), std::string("\n\n"), std::string("0\tm.map\t3\t2\t0\t0\t2\t1\t2.41421356\n")}) {
    const std::string scen = dir.write("n.scen", text);
    std::ostringstream out, err;
    EXPECT_EQ(run_scen_command(scen, "", out, err), kExitBadInput) << text;
    EXPECT_NE(err.str().find("n.scen:"), std::string::npos) << err.str();
    EXPECT_NE(err.str().find("'version 1'"), std::string::npos) << err.str();
    EXPECT_EQ(out.str().find("0 queries"), std::string::npos) << out.str();
  }
}

// ---- dmiasim scen on synthetic files ----

// A 4x3 map with a two-cell wall in the middle row; no diagonal may pass the wall's corners.
const char* kSmallMap =
    "type octile\r\n"
    "height 3\r\n"
    "width 4\r\n"
    "map\r\n"
    "....\r\n"
    ".@@.\r\n"
    "....\r\n";

TEST(ScenCommand, SyntheticFilesWithCrlfPass) {
  TempDir dir("ok");
  dir.write("maps/small.map", kSmallMap);
  // Lengths by hand: along the top row 3; corner to corner around the wall 5 (the diagonals by
  // the wall would cut its corners); middle-left to middle-right 1 + 3 + 1 = 5; start == goal 0.
  const std::string scen = dir.write("small.map.scen",
                                     "version 1\r\n"
                                     "0\tmaps/small.map\t4\t3\t0\t0\t3\t0\t3.00000000\r\n"
                                     "0\tmaps/small.map\t4\t3\t0\t0\t3\t2\t5.00000000\r\n"
                                     "0\tmaps/small.map\t4\t3\t0\t1\t3\t1\t5.00000000\r\n"
                                     "0\tmaps/small.map\t4\t3\t1\t0\t2\t0\t1.00000000\r\n"
                                     "0\tmaps/small.map\t4\t3\t2\t2\t2\t2\t0.00000000\r\n");
  std::ostringstream out, err;
  EXPECT_EQ(run_scen_command(scen, "", out, err), 0) << out.str() << err.str();
  EXPECT_NE(out.str().find("small.map.scen: 5 queries, 0 mismatches, "), std::string::npos) << out.str();
  EXPECT_EQ(err.str(), "");
}

TEST(ScenCommand, MapFoundByBaseNameOrOverride) {
  TempDir dir("base");
  dir.write("small.map", kSmallMap);
  const std::string scen = dir.write("s.scen", "version 1\n0 some/far/away/small.map 4 3 0 0 3 0 3\n");
  std::ostringstream out, err;
  EXPECT_EQ(run_scen_command(scen, "", out, err), 0) << err.str();
  // Nothing by that name: exit 2 with a hint; --map fixes it.
  const std::string scen2 = dir.write("t.scen", "version 1\n0 other.map 4 3 0 0 3 0 3\n");
  std::ostringstream out2, err2;
  EXPECT_EQ(run_scen_command(scen2, "", out2, err2), 2);
  EXPECT_NE(err2.str().find("t.scen:2: map file 'other.map' not found"), std::string::npos) << err2.str();
  EXPECT_NE(err2.str().find("--map"), std::string::npos);
  std::ostringstream out3, err3;
  EXPECT_EQ(run_scen_command(scen2, (dir.path() / "small.map").string(), out3, err3), 0) << err3.str();
}

TEST(ScenCommand, WrongOptimalLengthIsExitOne) {
  TempDir dir("wrong");
  dir.write("small.map", kSmallMap);
  const std::string scen = dir.write("w.scen",
                                     "version 1\n"
                                     "0\tsmall.map\t4\t3\t0\t0\t3\t0\t3.00000000\n"
                                     "0\tsmall.map\t4\t3\t0\t0\t3\t2\t4.50000000\n"
                                     "0\tsmall.map\t4\t3\t0\t0\t3\t2\t5.00040000\n");
  std::ostringstream out, err;
  EXPECT_EQ(run_scen_command(scen, "", out, err), 1);
  EXPECT_NE(out.str().find("w.scen:3: start (0,0) goal (3,2): expected 4.50000000, got 5.00000000"),
            std::string::npos)
      << out.str();
  EXPECT_EQ(out.str().find("w.scen:4:"), std::string::npos) << "within 1e-4 relative: " << out.str();
  EXPECT_NE(out.str().find("w.scen: 3 queries, 1 mismatches, "), std::string::npos) << out.str();
}

TEST(ScenCommand, BadInputIsExitTwo) {
  TempDir dir("badinput");
  dir.write("small.map", kSmallMap);
  std::ostringstream out, err;
  EXPECT_EQ(run_scen_command((dir.path() / "missing.scen").string(), "", out, err), 2);
  EXPECT_NE(err.str().find("cannot open scenario file"), std::string::npos) << err.str();
  const std::string wrong_size = dir.write("z.scen", "version 1\n0 small.map 5 3 0 0 3 0 3\n");
  std::ostringstream out2, err2;
  EXPECT_EQ(run_scen_command(wrong_size, "", out2, err2), 2);
  EXPECT_NE(err2.str().find("the query is for a 5x3 map"), std::string::npos) << err2.str();
  dir.write("broken.map", "type octile\nheight 3\nwidth 4\nmap\n....\n");
  const std::string broken = dir.write("y.scen", "version 1\n0 broken.map 4 3 0 0 3 0 3\n");
  std::ostringstream out3, err3;
  EXPECT_EQ(run_scen_command(broken, "", out3, err3), 2);
  EXPECT_NE(err3.str().find("broken.map:6: the file ends after 1 of 3 map rows"), std::string::npos) << err3.str();
}

// ---- the MovingAI benchmark data ----

TEST(ScenCommand, MovingAiVersionOneFilesHaveNoMismatches) {
  const std::string dir = movingai_dir();
  if (!fs::is_directory(dir)) GTEST_SKIP() << "MovingAI data not found at " << dir;
  for (const char* name : {"arena.map.scen", "random-32-32-20-random-1.scen", "lak303d.subset300.map.scen"}) {
    const std::string path = (fs::path(dir) / name).string();
    std::ostringstream out, err;
    EXPECT_EQ(run_scen_command(path, "", out, err), 0) << out.str() << err.str();
    EXPECT_NE(out.str().find(" 0 mismatches"), std::string::npos) << out.str();
    std::cout << out.str();
  }
}

}  // namespace
}  // namespace dmiasim
