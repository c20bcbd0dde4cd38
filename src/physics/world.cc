// The Box2D world behind PhysicsWorld. Kinematic movers follow their motion law exactly: each
// step computes the law's pose in double precision, gives the body the velocity that reaches it
// (so Box2D pushes dynamic bodies out of the way), and after the Box2D step puts the body exactly
// there with SetTransform. That also sidesteps b2_maxTranslation (2 m per step): a mover faster
// than 2 m / dt_s would be clamped by the solver, but the SetTransform after the step restores
// the law's pose, so its motion stays exact (only its push on dynamic bodies is clamped). The
// same holds for b2_maxRotation (90 degrees per step). Dynamic bodies have no law to restore:
// Box2D clamps them to 2 m per step, i.e. to 2 / dt_s m/s (20 m/s at dt_s = 0.1).
#include "physics/world.h"

#include <box2d/b2_distance.h>
#include <box2d/box2d.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <numbers>
#include <utility>

#include "core/rng.h"
#include "lattice/rasterise.h"
#include "physics/static_walls.h"

// Box2D 2.4.1 takes all its memory through b2Alloc_Default (an exported function its library calls
// through the PLT) and uses the pointer without a check: when malloc fails, a fixture, contact or
// tree node is written through null and the process dies of SIGSEGV. This definition takes the
// library's place in the binary (the executable's symbol is found first) and turns the failure into
// std::bad_alloc, which unwinds through Box2D's C++ (each of its allocations comes before the state
// it changes) to the run's own handler: one failed run, counted, instead of a crash of a sweep.
B2_API void* b2Alloc_Default(int32 size) {
  void* p = std::malloc(static_cast<std::size_t>(size > 0 ? size : 1));
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
B2_API void b2Free_Default(void* mem) { std::free(mem); }

// Box2D times the parts of every b2World::Step for b2World::GetProfile() (19 calls of its b2Timer,
// each a gettimeofday), which nothing in this program reads; on a virtual machine whose clock is
// kvm-clock those reads are about a quarter of a step's CPU. The timers are replaced the same way
// as the allocator (exported, called through the PLT), so the profile reads 0. The physics is
// untouched: no result depends on a timer.
b2Timer::b2Timer() { Reset(); }
void b2Timer::Reset() {
#if defined(__linux__) || defined(__APPLE__)
  m_start_sec = 0;
  m_start_usec = 0;
#endif
}
float b2Timer::GetMilliseconds() const { return 0.0f; }

namespace dmiasim {
namespace {

// Fixture userData.pointer: 0 = the robot, 1 = a wall or map cell, i + 2 = obstacle i.
constexpr std::uintptr_t kRobotTag = 0;
constexpr std::uintptr_t kWallTag = 1;
std::uintptr_t obstacle_tag(int i) { return static_cast<std::uintptr_t>(i) + 2; }

constexpr double kPi = std::numbers::pi;
double rad(double deg) { return deg * kPi / 180.0; }

b2Vec2 to_b2(const Vec2& v) { return b2Vec2(static_cast<float>(v.x()), static_cast<float>(v.y())); }
Vec2 from_b2(const b2Vec2& v) { return Vec2(v.x, v.y); }

Vec2 rotate(const Vec2& v, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return Vec2(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}

bool same_bits(const b2Transform& a, const b2Transform& b) {
  const float fa[4] = {a.p.x, a.p.y, a.q.s, a.q.c};
  const float fb[4] = {b.p.x, b.p.y, b.q.s, b.q.c};
  return std::memcmp(fa, fb, sizeof fa) == 0;
}

}  // namespace

struct PhysicsWorld::Impl {
  struct Obstacle {
    const ObstacleSpec* spec = nullptr;
    const ObstacleModel* om = nullptr;
    const ObstacleKind* kind = nullptr;   // its entry in the kind registry (scenario/obstacle_kind.h)
    BodyModel model = BodyModel::Static;  // kind->body, kept next to the state the step reads
    b2Body* body = nullptr;               // every body model but Cells
    std::vector<b2Body*> squares;         // Cells: one kinematic body per cell, head first
    // Copies of the spec fields every step reads, next to the state (see cache_step_fields()).
    bool scheduled = false;  // has schedule entries
    bool circle = false;
    double radius_m = 0.0;
    BodyState state;
    bool finite = true;  // finite(*this), as of the last step (outline() and spans() read it)
    // Kinematic laws run from an anchor pose at an anchor step (the start, or the last jump).
    KinematicAnchor anchor;
    // Targets of the current step for kinematic bodies.
    Vec2 target_m = Vec2::Zero();
    double target_rad = 0;
  };

  const Model& model;  // outlives the world (PhysicsWorld's constructor says so)
  b2World world{b2Vec2(0.0f, 0.0f)};
  b2Body* walls = nullptr;
  b2Body* robot = nullptr;
  Vec2 robot_m = Vec2::Zero();
  Rng rng;
  std::vector<Obstacle> obs;
  std::string fault;  // the first non-finite body state, see PhysicsWorld::fault()
  mutable std::vector<b2Fixture*> query_found;  // overlaps_at()'s candidates, reused
  // Each body's state before the step being taken, kept between steps so that a step allocates
  // nothing (a crawler's cells are copied into the capacity the last step left).
  struct Before {
    bool present;
    Vec2 p;
    double a;
    b2Transform xf;
    std::vector<Cell> cells;
  };
  std::vector<Before> before;
  std::vector<int> scheduled_ids, cell_ids, kinematic_ids;  // see index_bodies()
  mutable std::vector<Vec2> piece_m;          // one convex piece in world metres, for spans()
  mutable std::vector<CellSpan> piece_spans;  // for cells()

  explicit Impl(const Model& m) : model(m), rng(m.spec.seed, "obstacles") {}

  double dt_s() const { return model.spec.dt_s; }
  Vec2 cell_centre(Cell c) const { return {(c.x + 0.5) * model.cell_m, (c.y + 0.5) * model.cell_m}; }
  CellGrid grid() const { return CellGrid{model.width, model.height, model.static_blocked.data()}; }

  void add_wall_box(double x0_m, double y0_m, double x1_m, double y1_m) {
    b2PolygonShape box;
    const Vec2 centre((x0_m + x1_m) / 2, (y0_m + y1_m) / 2);
    box.SetAsBox(static_cast<float>((x1_m - x0_m) / 2), static_cast<float>((y1_m - y0_m) / 2), to_b2(centre),
                 0.0f);
    b2FixtureDef fd;
    fd.shape = &box;
    fd.userData.pointer = kWallTag;
    walls->CreateFixture(&fd);
  }

  void build_walls() {
    b2BodyDef bd;
    bd.type = b2_staticBody;
    walls = world.CreateBody(&bd);
    const double w_m = model.width * model.cell_m, h_m = model.height * model.cell_m;
    const double t_m = model.cell_m;  // border thickness
    add_wall_box(-t_m, -t_m, 0, h_m + t_m);
    add_wall_box(w_m, -t_m, w_m + t_m, h_m + t_m);
    add_wall_box(0, -t_m, w_m, 0);
    add_wall_box(0, h_m, w_m, h_m + t_m);
    // Map cells only: fixed obstacles are bodies of their own (their true shapes).
    const auto& map = model.spec.map.blocked;
    if (map.size() != static_cast<std::size_t>(model.width) * model.height) return;
    for (const CellRect& r : merge_blocked_cells(map, model.width, model.height))
      add_wall_box(r.x0 * model.cell_m, r.y0 * model.cell_m, r.x1 * model.cell_m, r.y1 * model.cell_m);
  }

  b2Body* make_square(Cell c, int index, bool enabled) {
    b2BodyDef bd;
    bd.type = b2_kinematicBody;
    bd.position = to_b2(cell_centre(c));
    bd.enabled = enabled;
    b2Body* b = world.CreateBody(&bd);
    b2PolygonShape box;
    const float half = static_cast<float>(model.cell_m / 2);
    box.SetAsBox(half, half);
    b2FixtureDef fd;
    fd.shape = &box;
    fd.userData.pointer = obstacle_tag(index);
    b->CreateFixture(&fd);
    return b;
  }

  void set_crawler_cells(int i, const std::vector<Cell>& cells) {
    Obstacle& o = obs[i];
    while (o.squares.size() > cells.size()) {
      world.DestroyBody(o.squares.back());
      o.squares.pop_back();
    }
    for (std::size_t k = 0; k < cells.size(); ++k) {
      if (k < o.squares.size())
        o.squares[k]->SetTransform(to_b2(cell_centre(cells[k])), 0.0f);
      else
        o.squares.push_back(make_square(cells[k], i, o.state.present));
    }
    o.state.crawler_cells = cells;
    o.state.position_m = cells.empty() ? Vec2::Zero() : cell_centre(cells.front());
  }

  void build_obstacle(int i) {
    Obstacle& o = obs[i];
    const ObstacleSpec& s = *o.spec;
    o.state.present = s.present;
    if (o.model == BodyModel::Cells) {
      set_crawler_cells(i, o.kind->cells(s));
      return;
    }
    b2BodyDef bd;
    switch (o.model) {
      case BodyModel::Static: bd.type = b2_staticBody; break;
      case BodyModel::Kinematic: bd.type = b2_kinematicBody; break;
      case BodyModel::Dynamic: bd.type = b2_dynamicBody; break;
      case BodyModel::Cells: break;
    }
    // The model put a waypoint mover's pose on its first point (the kind's compile hook).
    o.anchor.position_m = s.pose.position_m;
    o.anchor.angle_rad = rad(s.pose.angle_deg);
    o.state.position_m = o.anchor.position_m;
    o.state.angle_rad = o.anchor.angle_rad;
    bd.position = to_b2(o.anchor.position_m);
    bd.angle = static_cast<float>(std::remainder(o.anchor.angle_rad, 2 * kPi));
    bd.enabled = s.present;
    BodyMaterial material;
    if (o.model == BodyModel::Dynamic) {
      material = o.kind->material(s);
      bd.bullet = true;
      bd.linearDamping = 0.0f;
      bd.angularDamping = 0.0f;
      bd.linearVelocity = to_b2(material.velocity_mps);
      bd.angularVelocity = static_cast<float>(rad(material.angular_velocity_dps));
    }
    o.body = world.CreateBody(&bd);
    b2FixtureDef fd;
    fd.userData.pointer = obstacle_tag(i);
    if (o.model == BodyModel::Dynamic) {
      fd.density = static_cast<float>(material.density_kgpm2);
      fd.friction = static_cast<float>(material.friction);
      fd.restitution = static_cast<float>(material.restitution);
      // Bounce at any speed: the default threshold (1 m/s) makes slow impacts inelastic.
      fd.restitutionThreshold = 0.0f;
    }
    if (s.shape.kind == ShapeKind::Circle) {
      b2CircleShape circle;
      circle.m_radius = static_cast<float>(s.shape.radius_m);
      fd.shape = &circle;
      o.body->CreateFixture(&fd);
    } else {
      for (const auto& piece : o.om->pieces_m) {
        b2Vec2 pts[b2_maxPolygonVertices];
        assert(piece.size() >= 3 && piece.size() <= b2_maxPolygonVertices);
        for (std::size_t k = 0; k < piece.size(); ++k) pts[k] = to_b2(piece[k]);
        b2PolygonShape poly;
        poly.Set(pts, static_cast<int32>(piece.size()));
        fd.shape = &poly;
        o.body->CreateFixture(&fd);
      }
    }
  }

  // The spec fields step() and spans() read for every body every step, copied into Obstacle:
  // reading them from the specs (large, far apart) cost a cache miss per body and pass.
  void cache_step_fields() {
    for (Obstacle& o : obs) {
      o.scheduled = !o.spec->schedule.empty();
      o.circle = o.spec->shape.kind == ShapeKind::Circle;
      o.radius_m = o.spec->shape.radius_m;
      // The farthest any point of the body lies from its origin (pieces_m are local); a crawler's
      // cells are its shape (-1).
      double reach_m = o.radius_m;
      if (!o.circle) {
        reach_m = 0.0;
        for (const auto& piece : o.om->pieces_m) {
          for (const Vec2& v : piece) reach_m = std::max(reach_m, v.norm());
        }
      }
      o.state.reach_m = o.model == BodyModel::Cells ? -1.0 : reach_m;
    }
  }

  void apply_schedule(long k) {
    for (const int i : scheduled_ids) {
      const Obstacle& o = obs[static_cast<std::size_t>(i)];
      for (const ScheduleSpec& e : o.spec->schedule) {
        if (e.step != k) continue;
        switch (e.action) {
          case ScheduleAction::Appear:
            set_present(i, true);
            break;
          case ScheduleAction::Disappear:
            set_present(i, false);
            break;
          case ScheduleAction::Jump:
            jump(i, e, k);
            break;
        }
      }
    }
  }

  void set_present(int i, bool present) {
    Obstacle& o = obs[i];
    o.state.present = present;
    if (o.body) o.body->SetEnabled(present);
    for (b2Body* b : o.squares) b->SetEnabled(present);
  }

  void jump(int i, const ScheduleSpec& e, long k) {
    Obstacle& o = obs[i];
    if (o.model == BodyModel::Cells) {
      set_crawler_cells(i, e.cells);
      return;
    }
    const Vec2 p = e.pose.position_m;
    const double a = rad(e.pose.angle_deg);
    o.anchor.step = k;
    o.anchor.position_m = p;
    o.anchor.angle_rad = a;
    if (o.kind->jumped) o.kind->jumped(*o.spec, o.anchor, k, dt_s());
    o.state.position_m = p;
    o.state.angle_rad = a;
    o.body->SetTransform(to_b2(p), static_cast<float>(std::remainder(a, 2 * kPi)));
  }

  // One step of a cell body, by its kind's rule; only while present.
  void crawl(int i) {
    Obstacle& o = obs[i];
    if (!o.state.present || o.state.crawler_cells.empty()) return;
    o.kind->crawl(*o.spec, o.state.crawler_cells, grid(), rng);
    o.state.position_m = cell_centre(o.state.crawler_cells.front());
  }

  // Velocity that takes a kinematic body from where it is to (p, a) in one step.
  void drive(b2Body* b, const Vec2& p, double a) {
    const Vec2 v = (p - from_b2(b->GetPosition())) / dt_s();
    const double w = std::remainder(a - b->GetAngle(), 2 * kPi) / dt_s();
    b->SetLinearVelocity(to_b2(v));
    b->SetAngularVelocity(static_cast<float>(w));
  }

  // Puts a kinematic body on (p, a) if the Box2D step left it measurably elsewhere.
  static void settle(b2Body* b, const Vec2& p, double a) {
    const double off_m = (from_b2(b->GetPosition()) - p).norm();
    const double off_rad = std::abs(std::remainder(b->GetAngle() - a, 2 * kPi));
    // Float resolution at the body's coordinates, and never below a micrometre.
    const double tol_m = 1e-6 + 4e-7 * p.lpNorm<Eigen::Infinity>();
    if (off_m > tol_m || off_rad > 1e-6)
      b->SetTransform(to_b2(p), static_cast<float>(std::remainder(a, 2 * kPi)));
  }

  // The bodies each per-step pass needs, in obstacle order (most scenes have only one kind, so
  // the other passes then look at no body at all).
  void index_bodies() {
    scheduled_ids.clear();
    cell_ids.clear();
    kinematic_ids.clear();
    for (int i = 0; i < static_cast<int>(obs.size()); ++i) {
      if (obs[i].scheduled) scheduled_ids.push_back(i);
      if (obs[i].model == BodyModel::Cells) cell_ids.push_back(i);
      if (obs[i].model == BodyModel::Kinematic) kinematic_ids.push_back(i);
    }
  }

  // What the next step compares each body with to tell whether it moved: its state now. Kept
  // after each step (and after construction) instead of copied at the start of the next one, so
  // that a step visits each body once after the Box2D step and not once more before it.
  void remember(std::size_t i) {
    const Obstacle& o = obs[i];
    Before& b = before[i];
    b.present = o.state.present;
    b.p = o.state.position_m;
    b.a = o.state.angle_rad;
    if (o.model == BodyModel::Dynamic) b.xf = o.body->GetTransform();
    if (o.model == BodyModel::Cells) b.cells.assign(o.state.crawler_cells.begin(), o.state.crawler_cells.end());
  }

  void step(long k, const Vec2& robot_target_m) {
    apply_schedule(k);
    // Cell bodies draw from the one obstacle stream, in file order, only while present.
    for (const int i : cell_ids) crawl(i);

    for (const int i : kinematic_ids) {
      Obstacle& o = obs[static_cast<std::size_t>(i)];
      const KinematicPose pose = o.kind->law(*o.spec, o.anchor, k, dt_s());
      o.target_m = pose.position_m;
      o.target_rad = pose.angle_rad;
      drive(o.body, o.target_m, o.target_rad);
    }
    for (const int i : cell_ids) {
      Obstacle& o = obs[static_cast<std::size_t>(i)];
      for (std::size_t q = 0; q < o.squares.size(); ++q)
        drive(o.squares[q], cell_centre(o.state.crawler_cells[q]), 0.0);
    }

    world.Step(static_cast<float>(dt_s()), 8, 3);

    // One pass: the new state, which bodies moved, the first non-finite one (in obstacle order).
    // The state holds the laws' exact poses; the Box2D bodies are re-placed only when the solver
    // left them off target (a b2_maxTranslation / b2_maxRotation clamp). Re-placing every body
    // every step would shrink its predicted broad-phase box and re-insert it in the tree again.
    for (std::size_t i = 0; i < obs.size(); ++i) {
      Obstacle& o = obs[i];
      const Before& b = before[i];
      bool moved = b.present != o.state.present;
      switch (o.model) {
        case BodyModel::Kinematic:
          settle(o.body, o.target_m, o.target_rad);
          o.state.position_m = o.target_m;
          o.state.angle_rad = o.target_rad;
          moved = moved || ((o.state.present || b.present) && (b.p != o.state.position_m || b.a != o.state.angle_rad));
          break;
        case BodyModel::Cells:
          for (std::size_t q = 0; q < o.squares.size(); ++q)
            settle(o.squares[q], cell_centre(o.state.crawler_cells[q]), 0.0);
          moved = moved || ((o.state.present || b.present) && b.cells != o.state.crawler_cells);
          break;
        case BodyModel::Dynamic: {
          const b2Transform& xf = o.body->GetTransform();
          o.state.position_m = from_b2(xf.p);
          o.state.angle_rad = o.body->GetAngle();
          moved = moved || ((o.state.present || b.present) && !same_bits(b.xf, xf));
          break;
        }
        case BodyModel::Static:
          moved = moved || ((o.state.present || b.present) && (b.p != o.state.position_m || b.a != o.state.angle_rad));
          break;
      }
      o.finite = finite(o);
      if (fault.empty() && !o.finite) set_fault(o, k);
      o.state.moved = moved;
      remember(i);
    }
    robot->SetTransform(to_b2(robot_target_m), 0.0f);
    robot_m = robot_target_m;
  }

  void outline(int i, BodyOutline& out) const {
    out.polygons_m.clear();
    out.circle_centres_m.clear();
    out.circle_radii_m.clear();
    const Obstacle& o = obs[i];
    if (!o.state.present || !o.finite) return;
    if (o.model == BodyModel::Cells) {
      const double half_m = model.cell_m / 2;
      for (Cell c : o.state.crawler_cells) {
        const Vec2 m = cell_centre(c);
        out.polygons_m.push_back({m + Vec2(-half_m, -half_m), m + Vec2(half_m, -half_m),
                                  m + Vec2(half_m, half_m), m + Vec2(-half_m, half_m)});
      }
      return;
    }
    if (o.spec->shape.kind == ShapeKind::Circle) {
      out.circle_centres_m.push_back(o.state.position_m);
      out.circle_radii_m.push_back(o.spec->shape.radius_m);
      return;
    }
    for (const auto& piece : o.om->pieces_m) {
      std::vector<Vec2> world_m;
      world_m.reserve(piece.size());
      for (const Vec2& v : piece) world_m.push_back(o.state.position_m + rotate(v, o.state.angle_rad));
      out.polygons_m.push_back(std::move(world_m));
    }
  }

  // The cells of obstacle i as row spans, rasterised from the same outline as outline() gives,
  // without building it (no allocation once piece_m and the caller's buffer have grown). The
  // rotation's cosine and sine are taken once per body: the same values rotate() computes for
  // every vertex, so the vertices are bit for bit those of outline().
  void spans(int i, std::vector<CellSpan>& out) const {
    const Obstacle& o = obs[i];
    if (!o.state.present || !o.finite) return;
    if (o.model == BodyModel::Cells) {
      const double half_m = model.cell_m / 2;
      for (Cell c : o.state.crawler_cells) {
        const Vec2 m = cell_centre(c);
        const Vec2 square[4] = {m + Vec2(-half_m, -half_m), m + Vec2(half_m, -half_m), m + Vec2(half_m, half_m),
                                m + Vec2(-half_m, half_m)};
        rasterise_convex_spans(square, model.width, model.height, model.cell_m, out);
      }
    } else if (o.circle) {
      rasterise_circle_spans(o.state.position_m, o.radius_m, model.width, model.height, model.cell_m, out);
    } else {
      const double c = std::cos(o.state.angle_rad), s = std::sin(o.state.angle_rad);
      const Vec2& p = o.state.position_m;
      for (const auto& piece : o.om->pieces_m) {
        piece_m.resize(piece.size());
        for (std::size_t v = 0; v < piece.size(); ++v) {
          const Vec2& l = piece[v];
          piece_m[v] = p + Vec2(c * l.x() - s * l.y(), s * l.x() + c * l.y());
        }
        rasterise_convex_spans(piece_m, model.width, model.height, model.cell_m, out);
      }
    }
  }

  // Pieces of one body may share cells: span_cells() lists each cell once, in increasing order.
  void cells(int i, std::vector<int>& out) const {
    piece_spans.clear();
    spans(i, piece_spans);
    span_cells(piece_spans, model.width, out);
  }

  // A body whose state left float range or became NaN is never drawn or rasterised. A value
  // times zero is zero exactly when it is finite (inf * 0 and NaN * 0 are NaN), and a sum of
  // zeros is zero: one comparison for the six values.
  bool finite(const Obstacle& o) const {
    double zero = o.state.position_m.x() * 0.0 + o.state.position_m.y() * 0.0 + o.state.angle_rad * 0.0;
    if (o.body != nullptr) {
      const b2Vec2 v = o.body->GetLinearVelocity();
      zero += static_cast<double>(v.x) * 0.0 + static_cast<double>(v.y) * 0.0 +
              static_cast<double>(o.body->GetAngularVelocity()) * 0.0;
    }
    return zero == 0.0;
  }

  void set_fault(const Obstacle& o, long k) {
    fault = "obstacle '" + o.spec->id + "': its state became non-finite in step " + std::to_string(k) + " (position [" +
            std::to_string(o.state.position_m.x()) + ", " + std::to_string(o.state.position_m.y()) + "] m, angle " +
            std::to_string(o.state.angle_rad) +
            " rad); the physics cannot go on (values such as friction, density or speed past what Box2D's floats hold)";
  }

  std::vector<int> overlaps_at(const Vec2& disc_m) const {
    const double r_m = model.spec.robot.radius_m;
    b2AABB box;
    box.lowerBound = to_b2(disc_m - Vec2(r_m, r_m));
    box.upperBound = to_b2(disc_m + Vec2(r_m, r_m));
    // The candidates go into a buffer kept across calls: the loop asks every step, and the robot
    // beside a wall finds the wall's fixture each time (an allocation a step otherwise).
    struct Collect : b2QueryCallback {
      std::vector<b2Fixture*>& found;
      explicit Collect(std::vector<b2Fixture*>& into) : found(into) {}
      bool ReportFixture(b2Fixture* f) override {
        found.push_back(f);
        return true;
      }
    } collect(query_found);
    query_found.clear();
    world.QueryAABB(&collect, box);

    b2CircleShape disc;
    disc.m_radius = static_cast<float>(r_m);
    b2Transform robot_xf;
    robot_xf.Set(to_b2(disc_m), 0.0f);
    std::vector<int> hits;
    for (b2Fixture* f : collect.found) {
      const std::uintptr_t tag = f->GetUserData().pointer;
      if (tag == kRobotTag) continue;
      const int who = tag == kWallTag ? -1 : static_cast<int>(tag - 2);
      if (std::find(hits.begin(), hits.end(), who) != hits.end()) continue;
      // Distance between the cores (disc centre, polygon without Box2D's skin, circle centre):
      // the overlap is positive when it is below the radii by more than float noise.
      b2DistanceInput in;
      in.proxyA.Set(&disc, 0);
      in.proxyB.Set(f->GetShape(), 0);
      in.transformA = robot_xf;
      in.transformB = f->GetBody()->GetTransform();
      in.useRadii = false;
      b2SimplexCache cache;
      cache.count = 0;
      b2DistanceOutput outp;
      b2Distance(&outp, &cache, &in);
      const double other_r_m = f->GetType() == b2Shape::e_circle ? f->GetShape()->m_radius : 0.0;
      if (outp.distance < r_m + other_r_m - 1e-5) hits.push_back(who);
    }
    std::sort(hits.begin(), hits.end());
    return hits;
  }
};

PhysicsWorld::PhysicsWorld(const Model& model) : impl_(std::make_unique<Impl>(model)) {
  Impl& w = *impl_;
  w.build_walls();
  w.obs.resize(w.model.obstacles.size());
  for (std::size_t i = 0; i < w.obs.size(); ++i) {
    w.obs[i].om = &w.model.obstacles[i];
    w.obs[i].spec = &w.model.spec.obstacles[w.model.obstacles[i].spec_index];
    w.obs[i].kind = &obstacle_kind(w.obs[i].spec->motion);
    w.obs[i].model = w.obs[i].kind->body;
  }
  for (int i = 0; i < static_cast<int>(w.obs.size()); ++i) w.build_obstacle(i);
  w.cache_step_fields();
  w.index_bodies();

  b2BodyDef bd;
  bd.type = b2_kinematicBody;
  w.robot_m = w.cell_centre(w.model.spec.robot.start);
  bd.position = to_b2(w.robot_m);
  w.robot = w.world.CreateBody(&bd);
  b2CircleShape disc;
  disc.m_radius = static_cast<float>(w.model.spec.robot.radius_m);
  b2FixtureDef fd;
  fd.shape = &disc;
  fd.isSensor = true;
  fd.filter.maskBits = 0;  // no contacts: overlaps are found by explicit tests
  fd.userData.pointer = kRobotTag;
  w.robot->CreateFixture(&fd);

  // Entries at step 0 hold for the initial state.
  w.apply_schedule(0);
  w.before.resize(w.obs.size());
  for (std::size_t i = 0; i < w.obs.size(); ++i) {
    w.obs[i].finite = w.finite(w.obs[i]);
    w.remember(i);
  }
}

PhysicsWorld::~PhysicsWorld() = default;

void PhysicsWorld::step(long step_index, const Vec2& robot_target_m) {
  impl_->step(step_index, robot_target_m);
}

int PhysicsWorld::body_count() const { return static_cast<int>(impl_->obs.size()); }

const BodyState& PhysicsWorld::body(int i) const { return impl_->obs.at(i).state; }

void PhysicsWorld::outline(int i, BodyOutline& out) const { impl_->outline(i, out); }

void PhysicsWorld::cells(int i, std::vector<int>& out) const { impl_->cells(i, out); }

void PhysicsWorld::spans(int i, std::vector<CellSpan>& out) const { impl_->spans(i, out); }

Vec2 PhysicsWorld::robot_position() const { return impl_->robot_m; }

std::vector<int> PhysicsWorld::robot_overlaps() const { return impl_->overlaps_at(impl_->robot_m); }

std::vector<int> PhysicsWorld::overlaps_at(const Vec2& centre_m) const { return impl_->overlaps_at(centre_m); }

const std::string& PhysicsWorld::fault() const { return impl_->fault; }

}  // namespace dmiasim
