// The `map` section: inline rows, a MovingAI .map file, a ROS map_server YAML or an occupancy image.
#include "scenario/load/internal.h"

#include <algorithm>
#include <cctype>
#include <cstring>

#include "scenario/movingai.h"
#include "scenario/rosmap.h"

namespace dmiasim::load {

namespace {

const char* const kBlockedChars = "#@OTW";
const char* const kMapCharsText = "allowed: '.' free; '#', '@', 'O', 'T', 'W' blocked";

bool map_char_blocked(char ch, bool* ok) {
  *ok = true;
  if (ch == '.') return false;
  if (std::strchr(kBlockedChars, ch) != nullptr && ch != '\0') return true;
  *ok = false;
  return false;
}

}  // namespace

void Loader::read_map(const YAML::Node& n, ScenarioSpec& s, bool cell_m_given) {
  Fields f(r_, n, "map", kMapKeys);
  MapSpec& m = s.map;
  m.loc = r_.loc(n);
  std::vector<std::string> sources;
  for (const char* k : {"rows", "file", "ros", "image"}) {
    if (f.has(k)) sources.push_back(k);
  }
  if (sources.size() != 1) {
    r_.fail(n, "map", sources.empty() ? "has none of rows, file, ros, image" : "has both " + sources[0] + " and " + sources[1],
            "give exactly one: rows: [...] (inline ASCII), file: <MovingAI .map>, ros: <map_server .yaml> or "
            "image: <PGM or PNG>");
  }
  if (sources[0] != "image") {
    for (const char* k : {"occupied_thresh", "free_thresh", "negate", "mode"}) {
      if (f.has(k)) {
        r_.fail(f.key_node(k), f.path(k), "only for map.image",
                sources[0] == "ros" ? "the ROS YAML sets it; remove it here" : "remove it");
      }
    }
  }
  if (auto v = f.get("unknown")) {
    if (sources[0] != "ros" && sources[0] != "image") {
      r_.fail(f.key_node("unknown"), f.path("unknown"), "only for map.ros and map.image",
              "remove it: " + sources[0] + " maps have no unknown cells");
    }
    m.unknown_free = read_enum(r_, *v, "map.unknown", kUnknownNames, "unknown") == 1;
  }
  if (sources[0] == "rows") {
    read_rows(*f.get("rows"), s);
  } else if (sources[0] == "file") {
    read_map_file(*f.get("file"), s);
  } else if (sources[0] == "ros") {
    read_ros_map(*f.get("ros"), s, cell_m_given);
  } else {
    read_image_map(f, s);
  }
}

/// A map file named by `key` (relative to the scenario's folder): checked, resolved, returned.
fs::path Loader::map_path(const YAML::Node& n, const std::string& key, const std::string& what, MapSpec& m) {
  m.file = read_string(r_, n, key);
  if (m.file.empty()) r_.fail(n, key, "empty path", "write the path of " + what);
  fs::path p(m.file);
  if (p.is_relative() && !base_dir_.empty()) p = fs::path(base_dir_) / p;
  p = p.lexically_normal();
  std::error_code ec;
  const auto st = fs::status(p, ec);
  if (ec || !fs::exists(st)) {
    r_.fail(n, key, "file not found: " + p.string(), "relative paths start at the scenario file's folder");
  }
  if (!fs::is_regular_file(st)) r_.fail(n, key, "not a regular file: " + p.string(), "give the path of " + what);
  const std::uintmax_t bytes = fs::file_size(p, ec);
  if (ec) r_.fail(n, key, "cannot read " + p.string(), "check the file's permissions");
  if (bytes > kMaxMapBytes) {
    r_.fail(n, key, "map file is " + std::to_string(bytes) + " bytes", "allowed: at most 64 MiB (67108864 bytes)");
  }
  m.file_resolved = fs::absolute(p, ec).lexically_normal().string();
  if (ec) m.file_resolved = p.string();
  return p;
}

void Loader::take_grid(const YAML::Node& n, const std::string& key, GridMap g, ScenarioSpec& s) {
  check_cells(n, key, g.width, g.height);
  s.width = g.width;
  s.height = g.height;
  s.map.blocked = std::move(g.blocked);
}

void Loader::read_ros_map(const YAML::Node& n, ScenarioSpec& s, bool cell_m_given) {
  const fs::path p = map_path(n, "map.ros", "a ROS map_server .yaml file", s.map);
  MapSpec& m = s.map;
  m.format = "ros";
  RosMapYaml info;
  GridMap g = load_ros_map(p.string(), p.string(), &info, m.unknown_free, &m.unknown);  // errors name the YAML's or the image's position
  for (std::string& w : info.warnings) s.warnings.push_back(std::move(w));
  std::error_code ec;
  m.image_resolved = fs::absolute(info.image_resolved, ec).lexically_normal().string();
  m.occupancy = info.rule;
  m.resolution_m = info.resolution_m;
  m.origin = info.origin;
  if (!cell_m_given) s.cell_m = info.resolution_m;
  take_grid(n, "map.ros", std::move(g), s);
}

void Loader::read_image_map(const Fields& f, ScenarioSpec& s) {
  MapSpec& m = s.map;
  OccupancyRule& rule = m.occupancy;
  if (auto v = f.get("occupied_thresh")) rule.occupied_thresh = read_number(r_, *v, "map.occupied_thresh", kProbability);
  if (auto v = f.get("free_thresh")) rule.free_thresh = read_number(r_, *v, "map.free_thresh", kProbability);
  if (auto v = f.get("negate")) rule.negate = read_bool(r_, *v, "map.negate");
  if (auto v = f.get("mode")) rule.mode = static_cast<RosMapMode>(read_enum(r_, *v, "map.mode", kRosModeNames, "mode"));
  if (rule.free_thresh > rule.occupied_thresh) {
    const YAML::Node at = f.has("free_thresh") ? *f.get("free_thresh") : *f.get("occupied_thresh");
    r_.fail(at, f.has("free_thresh") ? "map.free_thresh" : "map.occupied_thresh",
            "free_thresh " + fmt_double(rule.free_thresh) + " is above occupied_thresh " + fmt_double(rule.occupied_thresh),
            "free_thresh must be <= occupied_thresh");
  }
  const YAML::Node n = *f.get("image");
  const fs::path p = map_path(n, "map.image", "a PGM or PNG image", m);
  m.format = "image";
  take_grid(n, "map.image", load_occupancy_image(p.string(), p.string(), rule, m.unknown_free, &m.unknown), s);
}

void Loader::read_rows(const YAML::Node& n, ScenarioSpec& s) {
  MapSpec& m = s.map;
  need_list(r_, n, "map.rows", "rows", 1, static_cast<std::size_t>(kMaxSide));
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = index_path("map.rows", i);
    const std::string row = read_string(r_, n[i], p);
    if (row.empty()) r_.fail(n[i], p, "empty row", "every row has one character per cell");
    if (i > 0 && row.size() != m.rows[0].size()) {
      r_.fail(n[i], p, "row has " + std::to_string(row.size()) + " characters, the first row has " +
                           std::to_string(m.rows[0].size()),
              "every row has the same length (one character per cell)");
    }
    m.rows.push_back(row);
  }
  const long long w = static_cast<long long>(m.rows[0].size()), h = static_cast<long long>(m.rows.size());
  check_cells(n, "map.rows", w, h);
  m.format = "ascii";
  s.width = static_cast<int>(w);
  s.height = static_cast<int>(h);
  m.blocked.assign(static_cast<std::size_t>(w * h), 0);
  for (std::size_t i = 0; i < m.rows.size(); ++i) {
    const std::string& row = m.rows[i];
    const long long y = h - 1 - static_cast<long long>(i);  // the top row first
    for (std::size_t x = 0; x < row.size(); ++x) {
      bool ok = false;
      const bool blocked = map_char_blocked(row[x], &ok);
      if (!ok) {
        SourceLoc at = r_.loc(n[i]);
        if (at.col > 0) at.col += static_cast<int>(x) + (is_quoted(n[i]) ? 1 : 0);
        r_.fail_at(at, index_path("map.rows", i),
                   "unknown map character '" + printable(std::string(1, row[x])) + "' at column " + std::to_string(x + 1),
                   kMapCharsText);
      }
      m.blocked[static_cast<std::size_t>(y * w) + x] = blocked ? 1 : 0;
    }
  }
}

void Loader::read_map_file(const YAML::Node& n, ScenarioSpec& s) {
  const fs::path p = map_path(n, "map.file", "a MovingAI .map file", s.map);
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (ext != ".map") {
    const bool yaml = ext == ".yaml" || ext == ".yml";
    const bool img = ext == ".pgm" || ext == ".png" || ext == ".ppm";
    r_.fail(n, "map.file", "unknown map format '" + printable(ext.empty() ? p.filename().string() : ext) + "'",
            yaml  ? "for a ROS map_server YAML write map: {ros: " + s.map.file + "}"
            : img ? "for an occupancy image write map: {image: " + s.map.file + "}"
                  : "allowed: a MovingAI .map file (or map.ros, map.image)");
  }
  s.map.format = "movingai";
  take_grid(n, "map.file", load_movingai_map(p.string()), s);  // its own errors name the map's line and column
}

}  // namespace dmiasim::load
