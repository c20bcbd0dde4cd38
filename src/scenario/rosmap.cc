#include "scenario/rosmap.h"

#include <cmath>

#include "image/pnm.h"

namespace dmiasim {

int map_server_value(const image::SampleImage& img, int x, int y, const OccupancyRule& rule) {
  const double maxval = img.maxval;
  double sum = 0.0;
  int n = 3;
  if (img.channels >= 3) {
    for (int c = 0; c < 3; ++c) sum += img.sample(x, y, c);
  } else {
    sum = 3.0 * img.sample(x, y, 0);  // a grey pixel is R = G = B
  }
  const double alpha = img.has_alpha() ? img.sample(x, y, img.channels - 1) : maxval;
  if (rule.mode == RosMapMode::Trinary && img.has_alpha()) {
    sum += alpha;  // map_server keeps this for compatibility: opacity averaged in with the colour
    ++n;
  }
  const double shade = sum / n / maxval;  // 0 black .. 1 white
  const double occ = rule.negate ? shade : 1.0 - shade;
  switch (rule.mode) {
    case RosMapMode::Trinary:
      if (rule.occupied_thresh < occ) return 100;
      if (occ < rule.free_thresh) return 0;
      return -1;
    case RosMapMode::Scale: {
      if (alpha != maxval) return -1;
      if (rule.occupied_thresh < occ) return 100;
      if (occ < rule.free_thresh) return 0;
      const double span = rule.occupied_thresh - rule.free_thresh;
      if (!(span > 0.0)) return 0;  // both thresholds equal occ: map_server divides 0 by 0; call it free
      return static_cast<int>(std::rint((occ - rule.free_thresh) / span * 100.0));
    }
    case RosMapMode::Raw: {
      const double percent = std::round(shade * 255.0);
      if (percent >= 0.0 && percent <= 100.0) return static_cast<int>(percent);
      return -1;
    }
  }
  return -1;
}

CellOccupancy classify_value(int value) {
  if (value < 0) return CellOccupancy::Unknown;
  if (value >= 100) return CellOccupancy::Occupied;
  return CellOccupancy::Free;  // trinary costmap: every value below lethal is free space
}

CellOccupancy classify_pixel(const image::SampleImage& img, int x, int y, const OccupancyRule& rule) {
  return classify_value(map_server_value(img, x, y, rule));
}

GridMap occupancy_grid(const image::SampleImage& img, const OccupancyRule& rule, bool unknown_free,
                       std::vector<std::uint8_t>* unknown) {
  GridMap g;
  g.width = img.width;
  g.height = img.height;
  const std::size_t n = static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height);
  g.blocked.assign(n, 0);
  if (unknown != nullptr) unknown->assign(n, 0);
  for (int r = 0; r < img.height; ++r) {
    const std::size_t row = static_cast<std::size_t>(img.height - 1 - r) * static_cast<std::size_t>(g.width);
    for (int x = 0; x < img.width; ++x) {
      const CellOccupancy c = classify_pixel(img, x, r, rule);
      const std::size_t i = row + static_cast<std::size_t>(x);
      if (c == CellOccupancy::Unknown && unknown != nullptr) (*unknown)[i] = 1;
      g.blocked[i] = c == CellOccupancy::Occupied || (c == CellOccupancy::Unknown && !unknown_free) ? 1 : 0;
    }
  }
  return g;
}

Cell map_frame_cell(const Vec2& point_m, const std::array<double, 3>& origin, double resolution_m) {
  // Clamped before the cast: a point far off the map stays far off it (and the cast is defined).
  auto to_cell = [&](double v_m, double origin_m) {
    const double c = std::floor((v_m - origin_m) / resolution_m);
    return static_cast<int>(std::isnan(c) ? -1.0 : std::fmax(-1e9, std::fmin(1e9, c)));
  };
  return {to_cell(point_m.x(), origin[0]), to_cell(point_m.y(), origin[1])};
}

GridMap load_occupancy_image(const std::string& path, const std::string& shown, const OccupancyRule& rule,
                             bool unknown_free, std::vector<std::uint8_t>* unknown) {
  return occupancy_grid(image::load_map_image(path, shown), rule, unknown_free, unknown);
}

GridMap load_ros_map(const std::string& path, const std::string& shown, RosMapYaml* info, bool unknown_free,
                     std::vector<std::uint8_t>* unknown) {
  RosMapYaml y = read_ros_map_yaml(path, shown);
  GridMap g = load_occupancy_image(y.image_resolved, y.image_resolved, y.rule, unknown_free, unknown);
  if (info != nullptr) *info = std::move(y);
  return g;
}

}  // namespace dmiasim
