// ROS map_server YAML (declared in scenario/rosmap.h): read with the scenario's own checks.
#include "scenario/load/internal.h"

#include <fstream>
#include <sstream>

#include "scenario/rosmap.h"

namespace dmiasim {

using namespace load;  // the loader's private helpers (scenario/load/internal.h)

RosMapYaml read_ros_map_yaml(const std::string& path, const std::string& shown) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({shown, 0, 0}, "", "cannot open the ROS map YAML", "check the path and its permissions");
  std::ostringstream buf;
  buf << in.rdbuf();
  std::string text = buf.str();
  if (text.size() > kMaxScenarioBytes) {
    throw InputError({shown, 0, 0}, "", "ROS map YAML is " + std::to_string(text.size()) + " bytes",
                     "allowed: at most 16 MiB (16777216 bytes)");
  }
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);  // UTF-8 BOM
  try {
    check_text(text, shown);
  } catch (const InputError& e) {  // the same check as for scenarios, with this file's fix
    throw InputError(e.loc(), "", e.problem(), "a ROS map YAML is a UTF-8 text file (was the image given instead?)");
  }
  std::string lf;
  lf.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') continue;
    lf += text[i];
  }
  Reader r(shown);
  const YAML::Node root = parse_yaml(lf, shown, "");
  if (!root.IsDefined() || root.IsNull()) {
    r.fail_at({shown, 0, 0}, "", "the ROS map YAML is empty",
              "write image, resolution, origin, occupied_thresh, free_thresh and negate");
  }
  static const std::vector<std::string> kRosKeys = {"image", "resolution", "origin", "occupied_thresh",
                                                     "free_thresh", "negate", "mode"};
  RosMapYaml y;
  // map_server reads only its own keys and ignores the rest (map_saver writes none, but tools add
  // e.g. frame_id): accepted here too, with a warning each.
  std::vector<std::string> allowed = kRosKeys;
  if (root.IsMap()) {
    for (auto it = root.begin(); it != root.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar()) continue;  // Fields reports it
      const std::string& name = key.Scalar();
      if (std::find(allowed.begin(), allowed.end(), name) != allowed.end()) continue;
      allowed.push_back(name);
      const SourceLoc at = r.loc(key);
      std::string w = at.file + ":" + std::to_string(at.line) + ":" + std::to_string(at.col) + ": " + printable(name) +
                      ": not a map_server key, ignored (as nav2 ignores it)";
      if (auto near = closest(name, kRosKeys)) w += "; did you mean " + *near + "?";
      y.warnings.push_back(std::move(w));
    }
  }
  Fields f(r, root, "", allowed);
  const YAML::Node image = f.need("image", "<the PGM or PNG file, relative to this YAML>");
  y.image = read_string(r, image, "image");
  if (y.image.empty()) r.fail(image, "image", "empty path", "write the PGM or PNG file's path");
  y.resolution_m = read_number(r, f.need("resolution", "<metres per pixel, e.g. 0.05>"), "resolution", kCellRange);
  const YAML::Node origin = f.need("origin", "[x_m, y_m, yaw_rad]");
  if (!origin.IsSequence() || origin.size() != 3) {
    r.fail(origin, "origin", "expected [x, y, yaw], got " + (origin.IsSequence() ? "a list of " + std::to_string(origin.size()) : describe(origin)),
           "write three numbers: the lower-left pixel's pose in metres and radians, e.g. [-10, -10, 0]");
  }
  for (std::size_t i = 0; i < 3; ++i) y.origin[i] = read_number(r, origin[i], index_path("origin", i), i < 2 ? kPositionRange : kAngleRange);
  const YAML::Node occ = f.need("occupied_thresh", "<a probability, e.g. 0.65>");
  y.rule.occupied_thresh = read_number(r, occ, "occupied_thresh", kProbability);
  const YAML::Node fre = f.need("free_thresh", "<a probability, e.g. 0.196>");
  y.rule.free_thresh = read_number(r, fre, "free_thresh", kProbability);
  if (y.rule.free_thresh > y.rule.occupied_thresh) {
    r.fail(fre, "free_thresh", "free_thresh " + fre.Scalar() + " is above occupied_thresh " + occ.Scalar(),
           "free_thresh must be <= occupied_thresh");
  }
  const YAML::Node neg = f.need("negate", "0 (black is occupied) or 1 (white is occupied)");
  if (neg.IsScalar() && !is_quoted(neg) && (neg.Scalar() == "0" || neg.Scalar() == "1")) {
    y.rule.negate = neg.Scalar() == "1";
  } else if (neg.IsScalar() && !is_quoted(neg) && (neg.Scalar() == "true" || neg.Scalar() == "false")) {
    y.rule.negate = neg.Scalar() == "true";
  } else {
    r.fail(neg, "negate", "expected 0 or 1, got " + describe(neg), "allowed: 0, 1 (or false, true)");
  }
  if (auto v = f.get("mode")) y.rule.mode = static_cast<RosMapMode>(read_enum(r, *v, "mode", kRosModeNames, "mode"));

  fs::path img(y.image);
  if (img.is_relative()) img = fs::path(path).parent_path() / img;
  img = img.lexically_normal();
  y.image_resolved = img.string();
  std::error_code ec;
  const auto st = fs::status(img, ec);
  if (ec || !fs::exists(st)) r.fail(image, "image", "file not found: " + img.string(), "relative paths start at this YAML file's folder");
  if (!fs::is_regular_file(st)) r.fail(image, "image", "not a regular file: " + img.string(), "give a PGM or PNG file");
  const std::uintmax_t bytes = fs::file_size(img, ec);
  if (ec) r.fail(image, "image", "cannot read " + img.string(), "check the file's permissions");
  if (bytes > kMaxMapBytes) {
    r.fail(image, "image", "image file is " + std::to_string(bytes) + " bytes", "allowed: at most 64 MiB (67108864 bytes)");
  }
  return y;
}

}  // namespace dmiasim
