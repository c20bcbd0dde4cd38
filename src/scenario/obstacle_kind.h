// Obstacle kinds: one entry per kind states, once, its name (the scenario's `type:`), its keys and
// how they are read and validated, its JSON echo, its body model and motion law, its drawing
// colour. The loader, the model, the physics world, the frames and the Python module ask this
// registry; none of them names a kind. The built-in kinds are one file each in scenario/kinds/.
//
// Every hook sees plain data only (no yaml-cpp, no Box2D): a kind reads its keys through
// KindKeys, and the physics world builds the body its BodyModel names and moves it by its law.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/cell.h"

namespace dmiasim {

struct ObstacleSpec;
struct ScenarioSpec;
class Rng;

/// Which kind an obstacle is: its index in the registry. The built-in kinds keep the indices
/// named here; a kind registered at run time gets the next one from register_obstacle_kind().
struct MotionKind {
  std::uint16_t index = 0;
  friend constexpr bool operator==(MotionKind, MotionKind) = default;

  static const MotionKind Static;     ///< never moves (but may be scheduled)
  static const MotionKind Velocity;   ///< kinematic, constant linear and angular velocity
  static const MotionKind Waypoints;  ///< kinematic, follows waypoints at a speed
  static const MotionKind Dynamic;    ///< a Box2D dynamic body: bounces off walls and other bodies
  static const MotionKind Crawler;    ///< a chain of lattice squares crawling a square per step (paper O1..O8)
};
inline constexpr MotionKind MotionKind::Static{0};
inline constexpr MotionKind MotionKind::Velocity{1};
inline constexpr MotionKind MotionKind::Waypoints{2};
inline constexpr MotionKind MotionKind::Dynamic{3};
inline constexpr MotionKind MotionKind::Crawler{4};

/// A registered kind's own parameters (ObstacleSpec::params): the kind derives from this and
/// casts back in its hooks. Built-in kinds keep theirs in ObstacleSpec's named fields.
struct KindParams {
  virtual ~KindParams() = default;
};

/// A closed or open interval of numbers a key accepts (its text goes into the error message).
struct KeyRange {
  double lo;
  double hi;
  bool lo_open = false;
  bool hi_open = false;
};

/// The ranges the scenario's limits give (scenarios/README.md "Limits"), for a kind's keys.
namespace key_range {
KeyRange position_m();     ///< |x| <= 1e7 m
KeyRange velocity_mps();   ///< each component within +-1e6 m/s
KeyRange speed_mps();      ///< [1e-6, 1e6] m/s
KeyRange angle_deg();      ///< +-1e6 degrees (also degrees per second)
KeyRange probability();    ///< [0, 1]
KeyRange non_negative();   ///< >= 0
KeyRange friction();       ///< [0, 10]
KeyRange density_kgpm2();  ///< [1e-6, 1e6] kg/m^2
}  // namespace key_range

/// The shortest text that reads back as `v`, as the loader prints numbers in its messages.
std::string key_number_text(double v);

/// One YAML map of a kind's keys (the obstacle's own map, or a map under one of its keys) as the
/// loader gives it to the kind: unknown and repeated keys are already rejected, and every read
/// that fails throws the loader's InputError with file:line:col, the key path and the fix (exit
/// status 2 in the CLI). Reading a missing key fails as a missing required key.
class KindKeys {
 public:
  virtual ~KindKeys() = default;
  virtual bool has(std::string_view key) const = 0;
  /// The key path of `key` in this map ("obstacles[2].dynamic.friction").
  virtual std::string path(std::string_view key) const = 0;
  /// Fails with "missing required key", "add KEY: HINT" when `key` is absent.
  virtual void require(std::string_view key, const std::string& hint) const = 0;
  virtual double number(std::string_view key, const KeyRange& range) const = 0;
  virtual bool flag(std::string_view key) const = 0;
  virtual Vec2 vec2(std::string_view key, const KeyRange& range) const = 0;
  /// A list of [x, y] of min_n or more entries (`of_what` names them in messages).
  virtual std::vector<Vec2> points(std::string_view key, const std::string& of_what, std::size_t min_n,
                                   const KeyRange& range) const = 0;
  /// One of `names`; returns its index (`noun` names the value in messages).
  virtual std::size_t choice(std::string_view key, const std::vector<std::string>& names,
                             const std::string& noun) const = 0;
  /// Lattice cells, head first: a 4-connected chain of free cells without repeats.
  virtual std::vector<Cell> chain(std::string_view key) const = 0;
  /// The map under `key`, whose keys must be among `allowed`; `hint` is the missing-key fix.
  virtual std::unique_ptr<KindKeys> map(std::string_view key, std::vector<std::string> allowed,
                                        const std::string& hint) const = 0;
  /// Fails at the key itself (the key should not be there) or at its value (the value is wrong).
  [[noreturn]] virtual void fail_key(std::string_view key, const std::string& problem,
                                     const std::string& fix) const = 0;
  [[noreturn]] virtual void fail_value(std::string_view key, const std::string& problem,
                                       const std::string& fix) const = 0;
  /// The scenario read so far (dt_s, cell_m, the lattice size and map; obstacles before this one).
  virtual const ScenarioSpec& scenario() const = 0;
};

/// What the physics world builds for a kind's obstacle.
enum class BodyModel {
  Static,     ///< a static body of its shape at its pose (burnt into the map when never scheduled)
  Kinematic,  ///< a kinematic body of its shape, put each step where ObstacleKind::law says
  Dynamic,    ///< a Box2D dynamic body of its shape and ObstacleKind::material: it bounces
  Cells,      ///< one lattice square per cell (no shape, no pose), moved by ObstacleKind::crawl
};

/// Whether a body of this model can ever move by itself: every model but Static (which moves only
/// by a scheduled jump). The reachability test at step 0 counts a body that cannot as blocking.
constexpr bool body_can_move(BodyModel m) { return m != BodyModel::Static; }

/// Where a kinematic law starts from: the initial pose at step 0, or the last scheduled jump.
struct KinematicAnchor {
  long step = 0;
  Vec2 position_m = Vec2::Zero();
  double angle_rad = 0.0;
  Vec2 offset_m = Vec2::Zero();  ///< set by ObstacleKind::jumped (e.g. a shift of the whole path)
};

struct KinematicPose {
  Vec2 position_m = Vec2::Zero();
  double angle_rad = 0.0;
};

/// A dynamic body's initial motion and material.
struct BodyMaterial {
  Vec2 velocity_mps = Vec2::Zero();
  double angular_velocity_dps = 0.0;
  double density_kgpm2 = 1.0;
  double friction = 0.0;
  double restitution = 1.0;
};

/// The lattice a cell body crawls on: a cell is open when inside and not a static map cell.
struct CellGrid {
  int width = 0;
  int height = 0;
  const std::uint8_t* static_blocked = nullptr;  ///< width * height, row-major from the bottom row
  bool open(Cell c) const {
    return c.x >= 0 && c.y >= 0 && c.x < width && c.y < height &&
           static_blocked[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width) +
                          static_cast<std::size_t>(c.x)] == 0;
  }
};

/// The registry's entry: everything that differs between obstacle kinds.
struct ObstacleKind {
  std::string name;  ///< the scenario's `type:` value; also the Python view's `motion`
  BodyModel body = BodyModel::Static;
  /// The obstacle's own keys beside id, type, present and schedule, in the order messages list
  /// them. A kind whose body is not Cells lists "shape" and "pose" (the loader reads those).
  std::vector<std::string> keys;
  /// Reads the kind's own keys into the spec (after the shape and pose, when it has them).
  std::function<void(const KindKeys& keys, ObstacleSpec& o)> read;
  /// Writes them back into the effective scenario's obstacle object, in the file's key names.
  std::function<void(const ObstacleSpec& o, nlohmann::json& out)> write;
  /// At compile time (model/): fills what the motion needs from the spec and checks what the loader
  /// could not (throws InputError at `key`, e.g. "obstacles[3]"). May be null.
  std::function<void(ObstacleSpec& o, const std::string& key)> compile;
  /// Kinematic: the pose at step `step` (time step * dt_s) from the anchor.
  std::function<KinematicPose(const ObstacleSpec& o, const KinematicAnchor& a, long step, double dt_s)> law;
  /// Kinematic, may be null: after a scheduled jump at `step` moved the anchor to the new pose.
  std::function<void(const ObstacleSpec& o, KinematicAnchor& a, long step, double dt_s)> jumped;
  /// Dynamic: the body's initial velocity and its material.
  std::function<BodyMaterial(const ObstacleSpec& o)> material;
  /// Cells: the cells at step 0, head first; `cells_key` is their key path under the obstacle.
  std::function<const std::vector<Cell>&(const ObstacleSpec& o)> cells;
  std::string cells_key;
  /// Cells: one step's move of a present body (head first, changed in place); every random draw
  /// comes from `rng`, the world's one obstacle stream, shared by the cell bodies in file order.
  std::function<void(const ObstacleSpec& o, std::vector<Cell>& cells, const CellGrid& grid, Rng& rng)> crawl;
  /// The frames' outline and fill colour (RGBA) of a body the robot can see; fixed bodies are drawn
  /// with the static map, unseen ones in grey (render/scene/scene.h, Palette).
  std::array<std::uint8_t, 4> colour = {110, 110, 110, 255};
};

/// Every kind, by index (MotionKind::index): the built-in ones, then the registered ones.
std::vector<std::string> obstacle_kind_names();
/// The entry of `kind`; it stays valid (and unchanged) for the life of the process.
const ObstacleKind& obstacle_kind(MotionKind kind);
/// The kind called `name`, if there is one.
const ObstacleKind* find_obstacle_kind(std::string_view name, MotionKind* kind = nullptr);

/// Adds a kind: scenario files may then name it in `type:`. Its obstacles keep their own
/// parameters in ObstacleSpec::params (a KindParams its read hook makes). Throws
/// std::invalid_argument for a name already taken or empty, a missing hook for its body model, or
/// keys that clash with id, type, present, schedule. Thread-safe; a kind cannot be removed.
MotionKind register_obstacle_kind(ObstacleKind kind);

}  // namespace dmiasim
