// The obstacle kind registry: the built-in kinds (one file each in scenario/kinds/), then the
// kinds registered at run time.
#include "scenario/obstacle_kind.h"

#include <algorithm>
#include <deque>
#include <limits>
#include <mutex>
#include <stdexcept>

namespace dmiasim {

// The built-in kinds, in MotionKind's order (scenario/kinds/<name>.cc).
ObstacleKind static_kind();
ObstacleKind velocity_kind();
ObstacleKind waypoints_kind();
ObstacleKind dynamic_kind();
ObstacleKind crawler_kind();

namespace {

void check_entry(ObstacleKind& k, const std::deque<ObstacleKind>& taken) {
  auto bad = [&](const std::string& why) { throw std::invalid_argument("obstacle kind '" + k.name + "': " + why); };
  if (k.name.empty()) bad("the name is empty");
  for (const ObstacleKind& t : taken)
    if (t.name == k.name) bad("the name is taken");
  for (const char* common : {"id", "type", "present", "schedule"})
    if (std::find(k.keys.begin(), k.keys.end(), common) != k.keys.end())
      bad(std::string("'") + common + "' is a key of every obstacle, not of one kind");
  if (k.body != BodyModel::Cells) {
    // A body with a shape: the loader reads shape and pose for it.
    for (const char* shaped : {"pose", "shape"})
      if (std::find(k.keys.begin(), k.keys.end(), shaped) == k.keys.end()) k.keys.insert(k.keys.begin(), shaped);
  }
  if (k.body == BodyModel::Kinematic && !k.law) bad("a kinematic body needs a law");
  if (k.body == BodyModel::Dynamic && !k.material) bad("a dynamic body needs a material");
  if (k.body == BodyModel::Cells && (!k.cells || !k.crawl || k.cells_key.empty()))
    bad("a cell body needs cells, cells_key and crawl");
}

struct Registry {
  std::mutex mutex;
  std::deque<ObstacleKind> kinds;  // a deque: entries never move, so references stay valid

  Registry() {
    for (ObstacleKind (*make)() : {static_kind, velocity_kind, waypoints_kind, dynamic_kind, crawler_kind}) {
      ObstacleKind k = make();
      check_entry(k, kinds);
      kinds.push_back(std::move(k));
    }
  }
};

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

std::vector<std::string> obstacle_kind_names() {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  std::vector<std::string> names;
  for (const ObstacleKind& k : r.kinds) names.push_back(k.name);
  return names;
}

const ObstacleKind& obstacle_kind(MotionKind kind) {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  return r.kinds.at(kind.index);
}

const ObstacleKind* find_obstacle_kind(std::string_view name, MotionKind* kind) {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  for (std::size_t i = 0; i < r.kinds.size(); ++i) {
    if (r.kinds[i].name != name) continue;
    if (kind != nullptr) kind->index = static_cast<std::uint16_t>(i);
    return &r.kinds[i];
  }
  return nullptr;
}

MotionKind register_obstacle_kind(ObstacleKind kind) {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  check_entry(kind, r.kinds);
  if (r.kinds.size() > std::numeric_limits<std::uint16_t>::max())
    throw std::invalid_argument("too many obstacle kinds");
  r.kinds.push_back(std::move(kind));
  return MotionKind{static_cast<std::uint16_t>(r.kinds.size() - 1)};
}

}  // namespace dmiasim
