// ROS map_server maps and plain occupancy images, read by nav2's rules: a pixel becomes
// map_server's value (nav2_map_server map_io.cpp, loadMapFromFile), and that value becomes a cell
// as the costmap's static layer reads it with nav2's defaults (trinary_costmap: true,
// lethal_threshold: 100, track_unknown_space: true).
//
// map_server: shade = the mean of R, G, B (a grey pixel counts three times) on 0..1; in trinary
// mode an image with alpha also averages its alpha in (so a transparent white pixel is darker);
// occ = shade with negate, else 1 - shade.
//   trinary: occ > occupied_thresh -> 100; occ < free_thresh -> 0; else -1 (unknown).
//   scale:   any pixel that is not opaque -> -1; then as trinary, except that between the
//            thresholds the value is rint(100 * (occ - free_thresh) / (occupied_thresh - free_thresh)).
//   raw:     round(255 * shade) if it is 0..100, else -1; thresholds and negate are not used.
// Static layer: -1 is unknown (blocked, or free with map.unknown: free, nav2's allow_unknown);
// 100 is occupied; 0..99 are free (the trinary costmap drops scale's costs).
// Image row 0 is the top: it becomes lattice row height-1 (y up), as nav2's map rows are.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "image/raster.h"
#include "scenario/movingai.h"
#include "scenario/spec.h"

namespace dmiasim {

enum class CellOccupancy : std::uint8_t { Free, Occupied, Unknown };

/// map_server's value of pixel (x, y), y counted from the image's top row: 0..100, or -1 (unknown).
int map_server_value(const image::SampleImage& img, int x, int y, const OccupancyRule& rule);

/// How nav2's static layer (default parameters) reads a map_server value.
CellOccupancy classify_value(int value);

/// The occupancy of pixel (x, y), y counted from the image's top row.
CellOccupancy classify_pixel(const image::SampleImage& img, int x, int y, const OccupancyRule& rule);

/// The whole image as a grid, y up: occupied cells blocked, unknown cells blocked unless
/// unknown_free. `unknown`, if given, gets 1 per unknown cell (same layout).
GridMap occupancy_grid(const image::SampleImage& img, const OccupancyRule& rule, bool unknown_free = false,
                       std::vector<std::uint8_t>* unknown = nullptr);

/// nav2's worldToMap for a map-frame point: the cell floor((x - origin_x) / resolution_m),
/// floor((y - origin_y) / resolution_m) (the origin's yaw is ignored, as nav2 ignores it). The
/// cell may be outside the map; the caller checks.
Cell map_frame_cell(const Vec2& point_m, const std::array<double, 3>& origin, double resolution_m);

/// A ROS map_server YAML file: image, resolution, origin, occupied_thresh, free_thresh, negate
/// (all required, as map_server requires them) and mode (optional, default trinary).
struct RosMapYaml {
  std::string image;           ///< as written in the YAML
  std::string image_resolved;  ///< relative to the YAML's folder, lexically normal
  double resolution_m = 0.0;   ///< metres per pixel, > 0
  std::array<double, 3> origin = {0.0, 0.0, 0.0};  ///< [x_m, y_m, yaw_rad] of the lower-left pixel
  OccupancyRule rule;
  /// Keys map_server does not read (e.g. frame_id): accepted, one warning each ("shown:line:col: ...").
  std::vector<std::string> warnings;
};

/// Reads and checks a ROS map YAML (implemented in load/ros_yaml.cc, with the loader's checks). `shown`
/// names the file in errors ("shown:line:col: key: problem; fix"); the image must exist.
RosMapYaml read_ros_map_yaml(const std::string& path, const std::string& shown);

/// The YAML and its PGM or PNG image as a grid. Fills `info` with the YAML's contents if given.
GridMap load_ros_map(const std::string& path, const std::string& shown, RosMapYaml* info = nullptr,
                     bool unknown_free = false, std::vector<std::uint8_t>* unknown = nullptr);

/// A plain PGM or PNG occupancy image as a grid, by the same rules.
GridMap load_occupancy_image(const std::string& path, const std::string& shown, const OccupancyRule& rule,
                             bool unknown_free = false, std::vector<std::uint8_t>* unknown = nullptr);

}  // namespace dmiasim
