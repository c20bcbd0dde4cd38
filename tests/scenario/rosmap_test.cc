// ROS map_server maps and plain occupancy images as scenario maps: map_server's pixel rules
// (thresholds, negate, trinary/scale/raw), the row flip, the cell size, and exact error messages.
#include "scenario/rosmap.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "image/png.h"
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

TEST(RosMapPixels, ThresholdsAreStrictAndScaleMatchesTrinary) {
  OccupancyRule rule;
  rule.occupied_thresh = 0.6;  // p = (255 - 102) / 255 = 0.6 exactly: not above, so not occupied
  rule.free_thresh = 0.6;
  EXPECT_EQ(one(102, rule), kUnknown);
  EXPECT_EQ(one(101, rule), kOcc);
  EXPECT_EQ(one(103, rule), kFree);
  OccupancyRule scale;
  scale.mode = RosMapMode::Scale;
  for (std::uint16_t v = 0; v <= 255; ++v) EXPECT_EQ(one(v, scale), one(v, OccupancyRule{})) << v;
}

TEST(RosMapPixels, RawReadsPercentages) {
  OccupancyRule raw;
  raw.mode = RosMapMode::Raw;
  EXPECT_EQ(one(0, raw), kFree);
  EXPECT_EQ(one(19, raw), kFree);      // 0.19 < 0.196
  EXPECT_EQ(one(20, raw), kUnknown);
  EXPECT_EQ(one(65, raw), kUnknown);   // 0.65 is not above 0.65
  EXPECT_EQ(one(66, raw), kOcc);
  EXPECT_EQ(one(100, raw), kOcc);
  EXPECT_EQ(one(101, raw), kUnknown);  // beyond 100 %
  EXPECT_EQ(one(255, raw), kUnknown);  // ROS's -1
}

TEST(RosMapPixels, ColourIsAveragedAlphaIgnoredDepthScaled) {
  const OccupancyRule rule;
  // RGB (255, 255, 0): mean 170, p = 0.333: unknown; (255, 255, 240): mean 250, free.
  EXPECT_EQ(classify_pixel(grey({255, 255, 0}, 1, 255, 3), 0, 0, rule), kUnknown);
  EXPECT_EQ(classify_pixel(grey({255, 255, 240}, 1, 255, 3), 0, 0, rule), kFree);
  // Grey + alpha: a transparent white pixel is still free (alpha is not averaged).
  EXPECT_EQ(classify_pixel(grey({255, 0}, 1, 255, 2), 0, 0, rule), kFree);
  EXPECT_EQ(classify_pixel(grey({0, 0, 0, 255}, 1, 255, 4), 0, 0, rule), kOcc);
  EXPECT_EQ(one(65535, rule, 65535), kFree);
  EXPECT_EQ(one(52685, rule, 65535), kUnknown);  // 205/255 of full scale
  EXPECT_EQ(one(1, rule, 1), kFree);             // maxval 1: 1 is white
  EXPECT_EQ(one(0, rule, 1), kOcc);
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
  EXPECT_EQ(err(std::string(kRosYaml) + "occupied_tresh: 1\n"),
            yaml + ":7:1: occupied_tresh: unknown key; did you mean occupied_thresh?");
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

TEST_F(RosMapFiles, ImageErrorsComeThroughWithTheImagesName) {
  write("maps/office.yaml", kRosYaml);
  write("maps/office.pgm", std::string("P5 4 3 255\n") + std::string(5, '\xfe'));
  EXPECT_EQ(error_of(std::string("map: {ros: maps/office.yaml}\n") + kRobot),
            p("maps/office.pgm") + ": truncated PGM: the samples start at byte 11 and need 12 bytes, the file has 5 "
            "(it ends at byte 16); the file is cut short; an image of 4 x 3 pixels with maxval 255 has 12 bytes of samples");
}

}  // namespace
}  // namespace dmiasim
