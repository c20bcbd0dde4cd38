// ROS map_server maps and plain occupancy images. A pixel becomes a cell by map_server's rules
// (ROS 1 image_loader): the mean of its colour channels, scaled to 0..255, is `avg` (alpha is
// not averaged); with negate, avg = 255 - avg; p = (255 - avg) / 255 is its occupancy.
// p > occupied_thresh: occupied; p < free_thresh: free; otherwise unknown, and unknown cells are
// blocked in our lattice (a planner must not route through space nobody has seen). Mode `scale`
// only differs from `trinary` in the costs it gives between the thresholds, which are all blocked
// here, so both give the same lattice. Mode `raw` reads avg as an occupancy percentage: 0..100
// compared with the thresholds as avg / 100, above 100 (255 is ROS's -1) unknown.
// Image row 0 is the top: it becomes lattice row height-1 (y up), as for MovingAI maps.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "image/raster.h"
#include "scenario/movingai.h"
#include "scenario/spec.h"

namespace dmiasim {

enum class CellOccupancy : std::uint8_t { Free, Occupied, Unknown };

/// The occupancy of pixel (x, y), y counted from the image's top row.
CellOccupancy classify_pixel(const image::SampleImage& img, int x, int y, const OccupancyRule& rule);

/// The whole image as a grid, y up; unknown cells are blocked.
GridMap occupancy_grid(const image::SampleImage& img, const OccupancyRule& rule);

/// A ROS map_server YAML file: image, resolution, origin, occupied_thresh, free_thresh, negate
/// (all required, as map_server requires them) and mode (optional, default trinary).
struct RosMapYaml {
  std::string image;           ///< as written in the YAML
  std::string image_resolved;  ///< relative to the YAML's folder, lexically normal
  double resolution_m = 0.0;   ///< metres per pixel, > 0
  std::array<double, 3> origin = {0.0, 0.0, 0.0};  ///< [x_m, y_m, yaw_rad] of the lower-left pixel
  OccupancyRule rule;
};

/// Reads and checks a ROS map YAML (implemented in load/ros_yaml.cc, with the loader's checks). `shown`
/// names the file in errors ("shown:line:col: key: problem; fix"); the image must exist.
RosMapYaml read_ros_map_yaml(const std::string& path, const std::string& shown);

/// The YAML and its PGM or PNG image as a grid. Fills `info` with the YAML's contents if given.
GridMap load_ros_map(const std::string& path, const std::string& shown, RosMapYaml* info = nullptr);

/// A plain PGM or PNG occupancy image as a grid, by the same rules.
GridMap load_occupancy_image(const std::string& path, const std::string& shown, const OccupancyRule& rule);

}  // namespace dmiasim
