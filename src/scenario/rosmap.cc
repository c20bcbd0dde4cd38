#include "scenario/rosmap.h"

#include <cmath>

#include "image/pnm.h"

namespace dmiasim {

CellOccupancy classify_pixel(const image::SampleImage& img, int x, int y, const OccupancyRule& rule) {
  const int colour = img.channels >= 3 ? 3 : 1;  // alpha is never averaged
  double sum = 0.0;
  for (int c = 0; c < colour; ++c) sum += img.sample(x, y, c);
  double avg = sum / colour * 255.0 / img.maxval;  // 0..255 whatever the bit depth
  if (rule.negate) avg = 255.0 - avg;
  double p = 0.0;
  if (rule.mode == RosMapMode::Raw) {
    const double percent = std::round(avg);
    if (percent > 100.0) return CellOccupancy::Unknown;
    p = percent / 100.0;
  } else {
    p = (255.0 - avg) / 255.0;
  }
  if (p > rule.occupied_thresh) return CellOccupancy::Occupied;
  if (p < rule.free_thresh) return CellOccupancy::Free;
  return CellOccupancy::Unknown;
}

GridMap occupancy_grid(const image::SampleImage& img, const OccupancyRule& rule) {
  GridMap g;
  g.width = img.width;
  g.height = img.height;
  g.blocked.assign(static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height), 0);
  for (int r = 0; r < img.height; ++r) {
    const std::size_t row = static_cast<std::size_t>(img.height - 1 - r) * static_cast<std::size_t>(g.width);
    for (int x = 0; x < img.width; ++x) {
      g.blocked[row + static_cast<std::size_t>(x)] = classify_pixel(img, x, r, rule) != CellOccupancy::Free ? 1 : 0;
    }
  }
  return g;
}

GridMap load_occupancy_image(const std::string& path, const std::string& shown, const OccupancyRule& rule) {
  return occupancy_grid(image::load_map_image(path, shown), rule);
}

GridMap load_ros_map(const std::string& path, const std::string& shown, RosMapYaml* info) {
  RosMapYaml y = read_ros_map_yaml(path, shown);
  GridMap g = load_occupancy_image(y.image_resolved, y.image_resolved, y.rule);
  if (info != nullptr) *info = std::move(y);
  return g;
}

}  // namespace dmiasim
