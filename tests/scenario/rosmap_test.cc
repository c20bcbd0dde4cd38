// ROS map_server maps and plain occupancy images as scenario maps: map_server's pixel rules
// (thresholds, negate, trinary/scale/raw), the row flip, the cell size, and exact error messages.
#include "scenario/rosmap.h"

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "image/png.h"
#include "planner/factory.h"
#include "scenario/loader.h"

namespace dmiasim {
namespace {

namespace fs = std::filesystem;

image::SampleImage grey(std::vector<std::uint16_t> v, int w, int maxval = 255, int channels = 1) {
  image::SampleImage img;
  img.width = w;
  img.height = static_cast<int>(v.size()) / (w * channels);
  img.channels = channels;
  img.maxval = maxval;
  img.samples = std::move(v);
  return img;
}

CellOccupancy one(std::uint16_t v, const OccupancyRule& rule, int maxval = 255) {
  return classify_pixel(grey({v}, 1, maxval), 0, 0, rule);
}

constexpr auto kFree = CellOccupancy::Free;
constexpr auto kOcc = CellOccupancy::Occupied;
constexpr auto kUnknown = CellOccupancy::Unknown;

TEST(RosMapPixels, TrinaryFollowsMapServer) {
  const OccupancyRule rule;  // 0.65 / 0.196, not negated
  EXPECT_EQ(one(0, rule), kOcc);        // black: p = 1
  EXPECT_EQ(one(89, rule), kOcc);       // p = 0.651
  EXPECT_EQ(one(90, rule), kUnknown);   // p = 0.647
  EXPECT_EQ(one(205, rule), kUnknown);  // map_saver's unknown grey: p = 0.19608 > 0.196
  EXPECT_EQ(one(206, rule), kFree);     // p = 0.192
  EXPECT_EQ(one(254, rule), kFree);     // map_saver's free
  EXPECT_EQ(one(255, rule), kFree);
  OccupancyRule neg = rule;
  neg.negate = true;
  EXPECT_EQ(one(0, neg), kFree);
  EXPECT_EQ(one(255, neg), kOcc);
  EXPECT_EQ(one(128, neg), kUnknown);
}

TEST(RosMapPixels, ThresholdsAreStrictAndScaleMiddleGreysAreFree) {
  OccupancyRule rule;
  rule.occupied_thresh = 0.6;  // p = (255 - 102) / 255 = 0.6 exactly: not above, so not occupied
  rule.free_thresh = 0.6;
  EXPECT_EQ(one(102, rule), kUnknown);
  EXPECT_EQ(one(101, rule), kOcc);
  EXPECT_EQ(one(103, rule), kFree);
  // Scale: between the thresholds map_server writes a cost 0..100, which nav2's trinary costmap
  // reads as free; only 100 (above occupied_thresh, or a ratio that rounds to 100) is lethal.
  OccupancyRule scale;
  scale.mode = RosMapMode::Scale;
  EXPECT_EQ(map_server_value(grey({89}, 1), 0, 0, scale), 100);  // occ 0.651
  EXPECT_EQ(map_server_value(grey({90}, 1), 0, 0, scale), 99);   // occ 0.647: rint(99.35)
  EXPECT_EQ(map_server_value(grey({128}, 1), 0, 0, scale), 67);  // occ 0.498: rint(66.5...)
  EXPECT_EQ(map_server_value(grey({205}, 1), 0, 0, scale), 0);   // map_saver's unknown grey is a 0 cost
  EXPECT_EQ(map_server_value(grey({206}, 1), 0, 0, scale), 0);   // below free_thresh
  EXPECT_EQ(one(90, scale), kFree);
  EXPECT_EQ(one(205, scale), kFree);
  EXPECT_EQ(one(89, scale), kOcc);
  EXPECT_EQ(classify_value(-1), kUnknown);
  EXPECT_EQ(classify_value(99), kFree);
  EXPECT_EQ(classify_value(100), kOcc);
}

TEST(RosMapPixels, RawIsTheValueItselfWithoutThresholdsOrNegate) {
  OccupancyRule raw;
  raw.mode = RosMapMode::Raw;
  for (bool negate : {false, true}) {
    raw.negate = negate;  // map_server's raw mode reads the shade before negate applies
    EXPECT_EQ(map_server_value(grey({37}, 1), 0, 0, raw), 37);
    EXPECT_EQ(one(0, raw), kFree);
    EXPECT_EQ(one(20, raw), kFree);     // thresholds play no part
    EXPECT_EQ(one(66, raw), kFree);
    EXPECT_EQ(one(99, raw), kFree);     // below the costmap's lethal 100: free
    EXPECT_EQ(one(100, raw), kOcc);
    EXPECT_EQ(one(101, raw), kUnknown);  // beyond 100 %
    EXPECT_EQ(one(255, raw), kUnknown);  // ROS's -1
  }
}

TEST(RosMapPixels, ColourIsAveragedAlphaAsMapServerDoesDepthScaled) {
  const OccupancyRule rule;
  // RGB (255, 255, 0): mean 170, p = 0.333: unknown; (255, 255, 240): mean 250, free.
  EXPECT_EQ(classify_pixel(grey({255, 255, 0}, 1, 255, 3), 0, 0, rule), kUnknown);
  EXPECT_EQ(classify_pixel(grey({255, 255, 240}, 1, 255, 3), 0, 0, rule), kFree);
  // Trinary averages alpha in: transparent white is (3 * 255 + 0) / 4 = 191.25, p = 0.25: unknown.
  EXPECT_EQ(classify_pixel(grey({255, 0}, 1, 255, 2), 0, 0, rule), kUnknown);
  EXPECT_EQ(classify_pixel(grey({0, 0, 0, 255}, 1, 255, 4), 0, 0, rule), kOcc);  // (0 + 255) / 4: p = 0.75
  // Scale: any pixel that is not opaque is unknown, even black or white.
  OccupancyRule scale;
  scale.mode = RosMapMode::Scale;
  EXPECT_EQ(classify_pixel(grey({255, 254}, 1, 255, 2), 0, 0, scale), kUnknown);
  EXPECT_EQ(classify_pixel(grey({255, 255}, 1, 255, 2), 0, 0, scale), kFree);
  EXPECT_EQ(one(65535, rule, 65535), kFree);
  EXPECT_EQ(one(52685, rule, 65535), kUnknown);  // 205/255 of full scale
  EXPECT_EQ(one(1, rule, 1), kFree);             // maxval 1: 1 is white
  EXPECT_EQ(one(0, rule, 1), kOcc);
}

TEST(RosMapPixels, MapFrameCellIsNav2sWorldToMapWithTheRowFlip) {
  // nav2 Costmap2D::worldToMap: mx = (int)((wx - origin_x) / resolution), the same for y; map row
  // my is image row height - 1 - my (map_io writes data[width * (height - y - 1) + x]).
  const std::array<double, 3> origin = {-15.1, -25.0, 0.3};  // the warehouse's origin, any yaw
  const double res = 0.03;
  for (const auto& [x_m, y_m] : std::vector<std::pair<double, double>>{{-15.1, -25.0}, {-15.085, -24.985},
                                                                        {0.0, 0.0}, {15.0, 25.1}, {-15.0701, -24.9399}}) {
    const Cell c = map_frame_cell(Vec2(x_m, y_m), origin, res);
    EXPECT_EQ(c.x, static_cast<int>((x_m - origin[0]) / res)) << x_m;
    EXPECT_EQ(c.y, static_cast<int>((y_m - origin[1]) / res)) << y_m;
  }
  EXPECT_EQ(map_frame_cell(Vec2(-15.2, 0.0), origin, res).x, -4);  // left of the origin: off the map
  // A 3 x 2 image whose only free pixel is its top-right one: map cell (2, 1).
  const GridMap g = occupancy_grid(grey({0, 0, 255, 0, 0, 0}, 3), OccupancyRule{});
  const Cell c = map_frame_cell(Vec2(1.0 + 2.5 * 0.5, 2.0 + 1.5 * 0.5), {1.0, 2.0, 0.0}, 0.5);
  EXPECT_EQ(c, (Cell{2, 1}));
  EXPECT_EQ(g.blocked[static_cast<std::size_t>(c.y * g.width + c.x)], 0);
}

TEST(RosMapPixels, GridFlipsRowsSoYGrowsUp) {
  // Top row: black, white; bottom row: white, white.
  const GridMap g = occupancy_grid(grey({0, 255, 255, 255}, 2), OccupancyRule{});
  EXPECT_EQ(g.width, 2);
  EXPECT_EQ(g.height, 2);
  EXPECT_EQ(g.blocked, (std::vector<std::uint8_t>{0, 0, 1, 0}));  // (0, 1) is blocked
}

class RosMapFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dmiasim_rosmap_test_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "maps");
  }
  void TearDown() override { fs::remove_all(dir_); }

  void write(const std::string& name, const std::string& content) {
    std::ofstream(dir_ / name, std::ios::binary) << content;
  }
  void write(const std::string& name, const std::vector<std::uint8_t>& content) {
    std::ofstream(dir_ / name, std::ios::binary)
        .write(reinterpret_cast<const char*>(content.data()), static_cast<std::streamsize>(content.size()));
  }
  /// 4 x 3 PGM: a black pixel top-left, map_saver's unknown grey bottom-right, the rest free.
  void write_office() {
    write("maps/office.pgm", std::string("P5\n# CREATOR: map_saver.cpp 0.050 m/pix\n4 3\n255\n") +
                                 std::string("\x00\xfe\xfe\xfe" "\xfe\xfe\xfe\xfe" "\xfe\xfe\xfe\xcd", 12));
  }
  ScenarioSpec load(const std::string& scenario) {
    write("s.yaml", scenario);
    return load_scenario_file((dir_ / "s.yaml").string());
  }
  std::string error_of(const std::string& scenario) {
    try {
      load(scenario);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(loaded)";
  }
  std::string p(const std::string& rel) const { return (dir_ / rel).lexically_normal().string(); }
  fs::path dir_;
};

const char* const kRosYaml =
    "image: office.pgm\nresolution: 0.05\norigin: [-1.5, -2.0, 0.0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n";
const char* const kRobot = "robot: {start: [1, 0], goal: [2, 2]}\n";

TEST_F(RosMapFiles, RosYamlWithPgm) {
  write_office();
  write("maps/office.yaml", kRosYaml);
  const ScenarioSpec s = load(std::string("map: {ros: maps/office.yaml}\n") + kRobot);
  EXPECT_EQ(s.map.format, "ros");
  EXPECT_EQ(s.map.file, "maps/office.yaml");
  EXPECT_EQ(s.map.image_resolved, p("maps/office.pgm"));
  EXPECT_EQ(s.width, 4);
  EXPECT_EQ(s.height, 3);
  EXPECT_DOUBLE_EQ(s.cell_m, 0.05);  // the resolution
  EXPECT_EQ(s.map.origin, (std::array<double, 3>{-1.5, -2.0, 0.0}));
  // Lattice rows from y = 0: the image's bottom row first. Unknown (x 3, y 0) and black (0, 2) are blocked.
  EXPECT_EQ(s.map.blocked, (std::vector<std::uint8_t>{0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0}));
  const nlohmann::json j = spec_to_json(s);
  EXPECT_EQ(j["map"], (nlohmann::json{{"ros", "maps/office.yaml"}}));
  EXPECT_EQ(spec_to_json(load_scenario_text(j.dump(), (dir_ / "s.yaml").string(), dir_.string())), j);
}

TEST_F(RosMapFiles, LatticeCellSizeWinsOverTheResolution) {
  write_office();
  write("maps/office.yaml", kRosYaml);
  const ScenarioSpec s = load(std::string("lattice: {cell_m: 0.5, width: 4}\nmap: {ros: maps/office.yaml}\n") + kRobot);
  EXPECT_DOUBLE_EQ(s.cell_m, 0.5);
  EXPECT_DOUBLE_EQ(s.map.resolution_m, 0.05);
  EXPECT_EQ(error_of(std::string("lattice: {height: 4}\nmap: {ros: maps/office.yaml}\n") + kRobot),
            p("s.yaml") + ":1:19: lattice.height: got 4 but the map is 3 cells high; remove it (it defaults to the "
            "map's) or write 3");
}

TEST_F(RosMapFiles, RosYamlWithNegatedPngAndAbsoluteImagePath) {
  // White is occupied when negated: a 3 x 1 PNG, white, black, mid grey.
  image::SampleImage img = grey({255, 0, 128}, 3);
  write("maps/n.png", image::encode_png_map(img));
  write("maps/n.yaml", "image: " + p("maps/n.png") +
                           "\nresolution: 1\norigin: [0, 0, 0]\nnegate: 1\noccupied_thresh: 0.65\nfree_thresh: 0.25\nmode: trinary\n");
  const ScenarioSpec s = load("map: {ros: maps/n.yaml}\nrobot: {start: [1, 0], goal: [1, 0]}\n");
  EXPECT_EQ(s.map.blocked, (std::vector<std::uint8_t>{1, 0, 1}));
  EXPECT_TRUE(s.map.occupancy.negate);
  EXPECT_DOUBLE_EQ(s.map.occupancy.free_thresh, 0.25);
}

TEST_F(RosMapFiles, PlainImageWithThresholds) {
  write("maps/x.png", image::encode_png_map(grey({0, 100, 160, 255}, 4)));  // p = 1, 0.61, 0.37, 0
  const ScenarioSpec a = load("map: {image: maps/x.png}\nrobot: {start: [3, 0], goal: [3, 0]}\n");
  EXPECT_EQ(a.map.format, "image");
  EXPECT_DOUBLE_EQ(a.cell_m, 1.0);
  EXPECT_EQ(a.map.blocked, (std::vector<std::uint8_t>{1, 1, 1, 0}));
  const ScenarioSpec b =
      load("map: {image: maps/x.png, occupied_thresh: 0.5, free_thresh: 0.5}\nrobot: {start: [3, 0], goal: [2, 0]}\n");
  EXPECT_EQ(b.map.blocked, (std::vector<std::uint8_t>{1, 1, 0, 0}));
  // Raw: the values are percentages; 160 and 255 are beyond 100, unknown.
  const ScenarioSpec c = load("map: {image: maps/x.png, mode: raw}\nrobot: {start: [0, 0], goal: [0, 0]}\n");
  EXPECT_EQ(c.map.blocked, (std::vector<std::uint8_t>{0, 1, 1, 1}));
  const ScenarioSpec d = load("map: {image: maps/x.png, negate: true}\nrobot: {start: [0, 0], goal: [0, 0]}\n");
  EXPECT_EQ(d.map.blocked, (std::vector<std::uint8_t>{0, 1, 1, 1}));  // p = 0, 0.39, 0.63, 1
  const nlohmann::json j = spec_to_json(b);
  EXPECT_EQ(j["map"], (nlohmann::json{{"image", "maps/x.png"}, {"occupied_thresh", 0.5}, {"free_thresh", 0.5},
                                      {"negate", false}, {"mode", "trinary"}}));
  EXPECT_EQ(spec_to_json(load_scenario_text(j.dump(), (dir_ / "s.yaml").string(), dir_.string())), j);
}

TEST_F(RosMapFiles, ScenarioMapKeyErrors) {
  write_office();
  write("maps/office.yaml", kRosYaml);
  EXPECT_EQ(error_of(std::string("map: {ros: maps/office.yaml, file: a.map}\n") + kRobot),
            p("s.yaml") + ":1:6: map: has both file and ros; give exactly one: rows: [...] (inline ASCII), file: "
            "<MovingAI .map>, ros: <map_server .yaml> or image: <PGM or PNG>");
  EXPECT_EQ(error_of(std::string("map: {ros: maps/office.yaml, negate: true}\n") + kRobot),
            p("s.yaml") + ":1:30: map.negate: only for map.image; the ROS YAML sets it; remove it here");
  EXPECT_EQ(error_of(std::string("map: {file: maps/office.yaml}\n") + kRobot),
            p("s.yaml") + ":1:13: map.file: unknown map format '.yaml'; for a ROS map_server YAML write map: {ros: "
            "maps/office.yaml}");
  EXPECT_EQ(error_of(std::string("map: {image: maps/office.pgm, free_thresh: 0.7}\n") + kRobot),
            p("s.yaml") + ":1:44: map.free_thresh: free_thresh 0.7 is above occupied_thresh 0.65; free_thresh must be "
            "<= occupied_thresh");
  EXPECT_EQ(error_of(std::string("map: {image: maps/office.pgm, mode: trinery}\n") + kRobot),
            p("s.yaml") + ":1:37: map.mode: unknown mode 'trinery'; did you mean trinary? allowed: trinary, scale, raw");
  EXPECT_EQ(error_of(std::string("map: {image: maps/none.png}\n") + kRobot),
            p("s.yaml") + ":1:14: map.image: file not found: " + p("maps/none.png") +
                "; relative paths start at the scenario file's folder");
  EXPECT_EQ(error_of("map: {image: maps/office.pgm}\nrobot: {start: [0, 2], goal: [2, 2]}\n"),
            p("s.yaml") + ":2:16: robot.start: cell (0, 2) is blocked in the map; choose a free ('.') cell");
}

TEST_F(RosMapFiles, RosYamlErrorsNameTheYamlsLineAndColumn) {
  write_office();
  const std::string yaml = p("maps/office.yaml");
  auto err = [&](const std::string& ros) {
    write("maps/office.yaml", ros);
    return error_of(std::string("map: {ros: maps/office.yaml}\n") + kRobot);
  };
  EXPECT_EQ(err("image: office.pgm\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"),
            yaml + ":1:1: negate: missing required key; add negate: 0 (black is occupied) or 1 (white is occupied)");
  // A key map_server does not read is ignored there, so here too, with a warning (see below);
  // a misspelt required key is still a missing key.
  EXPECT_EQ(err("image: office.pgm\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_tresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n"),
            yaml + ":1:1: occupied_thresh: missing required key; add occupied_thresh: <a probability, e.g. 0.65>");
  EXPECT_EQ(err("image: office.pgm\nresolution: 0\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n"),
            yaml + ":2:13: resolution: got 0; allowed: a number in [0.001, 1e+07]");
  EXPECT_EQ(err("image: office.pgm\nresolution: 0.05\norigin: [0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n"),
            yaml + ":3:9: origin: expected [x, y, yaw], got a list of 2; write three numbers: the lower-left pixel's "
                   "pose in metres and radians, e.g. [-10, -10, 0]");
  EXPECT_EQ(err("image: office.pgm\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 1.5\nfree_thresh: 0.196\nnegate: 0\n"),
            yaml + ":4:18: occupied_thresh: got 1.5; allowed: a number in [0, 1]");
  EXPECT_EQ(err("image: office.pgm\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 2\n"),
            yaml + ":6:9: negate: expected 0 or 1, got '2'; allowed: 0, 1 (or false, true)");
  EXPECT_EQ(err("image: nope.pgm\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n"),
            yaml + ":1:8: image: file not found: " + p("maps/nope.pgm") + "; relative paths start at this YAML file's folder");
  EXPECT_EQ(err("image: office.pgm\nresolution: [0.05\n"),
            yaml + ":3:1: YAML syntax error: end of sequence flow not found; check the indentation, quotes and brackets here");
  EXPECT_EQ(err(""), yaml + ": the ROS map YAML is empty; write image, resolution, origin, occupied_thresh, free_thresh and negate");
}

TEST_F(RosMapFiles, KeysMapServerIgnoresAreAcceptedWithAWarning) {
  write_office();
  write("maps/office.yaml", std::string(kRosYaml) + "frame_id: map\noccupied_tresh: 1\n");
  const ScenarioSpec s = load(std::string("map: {ros: maps/office.yaml}\n") + kRobot);
  EXPECT_EQ(s.width, 4);
  ASSERT_EQ(s.warnings.size(), 2u);
  const std::string yaml = p("maps/office.yaml");
  EXPECT_EQ(s.warnings[0], yaml + ":7:1: frame_id: not a map_server key, ignored (as nav2 ignores it)");
  EXPECT_EQ(s.warnings[1],
            yaml + ":8:1: occupied_tresh: not a map_server key, ignored (as nav2 ignores it); did you mean occupied_thresh?");
}

// 8-pixel strips in every mode, negate and alpha, read from real files through the ROS YAML: the
// blocked cells are nav2's occupied or unknown cells (map_io.cpp's values read by the static
// layer with its defaults), worked out by hand from nav2's formulas:
//   shade = (R + G + B [+ alpha, trinary only]) / n / 255; occ = negate ? shade : 1 - shade.
TEST_F(RosMapFiles, StripsInEveryModeBlockNav2sOccupiedAndUnknownCells) {
  const std::vector<std::uint16_t> strip = {0, 89, 90, 128, 205, 206, 254, 255};
  const std::vector<std::uint16_t> raw_strip = {0, 50, 99, 100, 101, 205, 254, 255};
  const std::vector<std::uint16_t> alpha = {255, 255, 0, 128, 255, 0, 200, 0};
  struct Case {
    const char* mode;
    int negate;
    bool with_alpha;
    std::vector<std::uint8_t> blocked;
  };
  const std::vector<Case> cases = {
      // occ 1, .651, .647, .498, .196(1), .192, .004, 0 against 0.65 / 0.196: O O U U U F F F
      {"trinary", 0, false, {1, 1, 1, 1, 1, 0, 0, 0}},
      // alpha averaged in: 205 opaque is (615 + 255) / 4 = 217.5, occ .147: free; 206 transparent
      // is 154.5, occ .394: unknown; 255 transparent is 191.25, occ .25: unknown
      {"trinary", 0, true, {1, 1, 1, 1, 0, 1, 0, 1}},
      // occ = shade: 0 free, then unknown up to .65, occupied from 205 (.804)
      {"trinary", 1, false, {0, 1, 1, 1, 1, 1, 1, 1}},
      // black with alpha 255 has shade .25: unknown, not free
      {"trinary", 1, true, {1, 1, 1, 1, 1, 1, 1, 1}},
      // between the thresholds a cost (99, 67, 0): free under the trinary costmap
      {"scale", 0, false, {1, 1, 0, 0, 0, 0, 0, 0}},
      // every pixel that is not opaque is unknown
      {"scale", 0, true, {1, 1, 1, 1, 0, 1, 1, 1}},
      {"scale", 1, false, {0, 0, 0, 0, 1, 1, 1, 1}},
      {"scale", 1, true, {0, 0, 1, 1, 1, 1, 1, 1}},
      // raw: the value itself, 100 lethal, above 100 unknown; negate and alpha play no part
      {"raw", 0, false, {0, 0, 0, 1, 1, 1, 1, 1}},
      {"raw", 0, true, {0, 0, 0, 1, 1, 1, 1, 1}},
      {"raw", 1, false, {0, 0, 0, 1, 1, 1, 1, 1}},
      {"raw", 1, true, {0, 0, 0, 1, 1, 1, 1, 1}},
  };
  for (const Case& c : cases) {
    const std::vector<std::uint16_t>& values = std::string(c.mode) == "raw" ? raw_strip : strip;
    std::string image;
    if (c.with_alpha) {
      std::vector<std::uint16_t> ga;
      for (std::size_t i = 0; i < values.size(); ++i) {
        ga.push_back(values[i]);
        ga.push_back(alpha[i]);
      }
      image = "maps/strip.png";
      write(image, image::encode_png_map(grey(ga, 8, 255, 2)));
    } else {
      std::string pgm = "P5\n8 1\n255\n";
      for (std::uint16_t v : values) pgm += static_cast<char>(v);
      image = "maps/strip.pgm";
      write(image, pgm);
    }
    write("maps/strip.yaml", "image: " + fs::path(image).filename().string() + "\nmode: " + c.mode +
                                 "\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: " + std::to_string(c.negate) +
                                 "\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    std::vector<std::uint8_t> unknown;
    const GridMap g = load_ros_map(p("maps/strip.yaml"), "strip.yaml", nullptr, false, &unknown);
    EXPECT_EQ(g.blocked, c.blocked) << c.mode << " negate " << c.negate << " alpha " << c.with_alpha;
    // With map.unknown: free (nav2's allow_unknown) only the occupied cells stay blocked.
    const GridMap open = load_ros_map(p("maps/strip.yaml"), "strip.yaml", nullptr, true);
    for (std::size_t i = 0; i < g.blocked.size(); ++i) {
      EXPECT_EQ(open.blocked[i], g.blocked[i] && !unknown[i]) << c.mode << " pixel " << i;
    }
  }
}

TEST_F(RosMapFiles, UnknownCellsAreBlockedByDefaultOrFree) {
  write_office();
  write("maps/office.yaml", kRosYaml);
  const ScenarioSpec a = load(std::string("map: {ros: maps/office.yaml}\n") + kRobot);
  EXPECT_FALSE(a.map.unknown_free);
  EXPECT_EQ(a.map.unknown, (std::vector<std::uint8_t>{0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(a.map.blocked[3], 1);
  const ScenarioSpec b = load(std::string("map: {ros: maps/office.yaml, unknown: free}\n") +
                              "robot: {start: [3, 0], goal: [2, 2]}\n");
  EXPECT_TRUE(b.map.unknown_free);
  EXPECT_EQ(b.map.blocked, (std::vector<std::uint8_t>{0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0}));
  EXPECT_EQ(spec_to_json(b)["map"], (nlohmann::json{{"ros", "maps/office.yaml"}, {"unknown", "free"}}));
  EXPECT_EQ(error_of("map: {rows: ['..'], unknown: free}\nrobot: {start: [0, 0], goal: [1, 0]}\n"),
            p("s.yaml") + ":1:21: map.unknown: only for map.ros and map.image; remove it: rows maps have no unknown cells");
  EXPECT_EQ(error_of(std::string("map: {ros: maps/office.yaml, unknown: maybe}\n") + kRobot),
            p("s.yaml") + ":1:39: map.unknown: unknown unknown 'maybe'; allowed: blocked, free");
}

TEST_F(RosMapFiles, StartAndGoalInMapFrameMetresGoThroughTheOrigin) {
  write_office();  // 4 x 3 at 0.05 m, origin (-1.5, -2.0): cell (x, y) spans x_m = -1.5 + 0.05 x ...
  write("maps/office.yaml", kRosYaml);
  const ScenarioSpec s = load("map: {ros: maps/office.yaml}\nrobot: {start_m: [-1.4499, -1.999], goal_m: [-1.37, -1.89]}\n");
  EXPECT_EQ(s.robot.start, (Cell{1, 0}));  // floor(0.0501 / 0.05), floor(0.001 / 0.05)
  EXPECT_EQ(s.robot.goal, (Cell{2, 2}));   // floor(0.13 / 0.05), floor(0.11 / 0.05)
  ASSERT_TRUE(s.robot.start_m.has_value());
  EXPECT_DOUBLE_EQ(s.robot.start_m->x(), -1.4499);
  const std::string f = p("s.yaml");
  EXPECT_EQ(error_of("map: {ros: maps/office.yaml}\nrobot: {start_m: [-1.6, -1.9], goal: [2, 2]}\n"),
            f + ":2:18: robot.start_m: point (-1.6, -1.9) m is outside the map; allowed: x in [-1.5, -1.3), y in "
                "[-2, -1.85) m (the map's origin and size)");
  EXPECT_EQ(error_of("map: {ros: maps/office.yaml}\nrobot: {start: [1, 0], goal_m: [-1.49, -1.86]}\n"),
            f + ":2:32: robot.goal_m: point (-1.49, -1.86) m falls in cell (0, 2), which is blocked in the map; "
                "choose a point in free space");
  EXPECT_EQ(error_of("map: {ros: maps/office.yaml}\nrobot: {start: [1, 0], start_m: [0, 0], goal: [2, 2]}\n"),
            f + ":2:24: robot.start_m: both start and start_m are given; give one: start: [x, y] (a cell) or "
                "start_m: [x_m, y_m] (map-frame metres)");
  // On other maps the frame starts at the lattice's corner.
  const ScenarioSpec r = load("map: {rows: ['....']}\nlattice: {cell_m: 0.5}\nrobot: {start_m: [0.2, 0.3], goal_m: [1.9, 0.1]}\n");
  EXPECT_EQ(r.robot.start, (Cell{0, 0}));
  EXPECT_EQ(r.robot.goal, (Cell{3, 0}));
}

TEST_F(RosMapFiles, TheRobotsFootprintKeysDefaultsAndErrors) {
  write_office();
  write("maps/office.yaml", kRosYaml);
  // A ROS map gives a robot of nav2's size; other maps the paper's 0.3 cells.
  EXPECT_DOUBLE_EQ(load(std::string("map: {ros: maps/office.yaml}\n") + kRobot).robot.radius_m, kRosMapRobotRadiusM);
  EXPECT_DOUBLE_EQ(load("map: {rows: ['....']}\nlattice: {cell_m: 0.5}\nrobot: {start: [0, 0], goal: [3, 0]}\n").robot.radius_m, 0.15);
  const ScenarioSpec s = load(std::string("map: {ros: maps/office.yaml}\n") +
                              "robot: {start: [1, 0], goal: [2, 2], radius_m: 0.1, inflation_radius_m: 0.3, cost_scaling_factor: 3}\n");
  EXPECT_DOUBLE_EQ(s.robot.inflation_radius_m, 0.3);
  EXPECT_DOUBLE_EQ(s.robot.cost_scaling_factor, 3.0);
  EXPECT_EQ(spec_to_json(s)["robot"]["inflation_radius_m"], 0.3);
  const std::string f = p("s.yaml");
  EXPECT_EQ(error_of(std::string("map: {ros: maps/office.yaml}\n") +
                     "robot: {start: [1, 0], goal: [2, 2], radius_m: 0.2, inflation_radius_m: 0.1}\n"),
            f + ":2:73: robot.inflation_radius_m: the band ends at 0.1 m, inside the robot's radius 0.2 m; give at "
                "least robot.radius_m (nav2's inflation_radius is measured from the obstacle), or 0 for none");
  EXPECT_EQ(error_of(std::string("map: {ros: maps/office.yaml}\n") + "robot: {start: [1, 0], goal: [2, 2], radius_m: 7}\n"),
            f + ":2:48: robot.radius_m: the robot's radius 7 m is 140 cells of 0.05 m; allowed: at most 128 cells "
                "(6.4 m); give a smaller robot.radius_m or a larger lattice.cell_m");
}

TEST_F(RosMapFiles, ImageErrorsComeThroughWithTheImagesName) {
  write("maps/office.yaml", kRosYaml);
  write("maps/office.pgm", std::string("P5 4 3 255\n") + std::string(5, '\xfe'));
  EXPECT_EQ(error_of(std::string("map: {ros: maps/office.yaml}\n") + kRobot),
            p("maps/office.pgm") + ": truncated PGM: the samples start at byte 11 and need 12 bytes, the file has 5 "
            "(it ends at byte 16); the file is cut short; an image of 4 x 3 pixels with maxval 255 has 12 bytes of samples");
}

}  // namespace
}  // namespace dmiasim
