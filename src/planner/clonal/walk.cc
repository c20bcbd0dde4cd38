#include "planner/clonal/walk.h"

#include <algorithm>
#include <cstdlib>

#include "lattice/lattice.h"

namespace dmiasim {

namespace {

// A lattice path from a to b with the fewest turns a lattice path can have: 8-connected, the
// diagonal moves and the straight ones each in one run (one turn at most); 4-connected, the x
// moves and the y moves each in one run. Which run comes first is drawn at random. (A Bresenham
// line at a shallow angle alternates its two moves and pays a turn at nearly every cell: the
// turn term C of eq. 2 counts each.)
class LegStepper {
 public:
  LegStepper(Cell a, Cell b, Connectivity conn, bool straight_first) : c_(a), b_(b) {
    const int dx = b.x - a.x, dy = b.y - a.y;
    const int sx = dx > 0 ? 1 : dx < 0 ? -1 : 0, sy = dy > 0 ? 1 : dy < 0 ? -1 : 0;
    const int ax = std::abs(dx), ay = std::abs(dy);
    Move first{}, second{};
    if (conn == Connectivity::Eight) {
      const Move diag{sx, sy, std::min(ax, ay)};
      const Move straight = ax >= ay ? Move{sx, 0, ax - ay} : Move{0, sy, ay - ax};
      first = straight_first ? straight : diag;
      second = straight_first ? diag : straight;
    } else {
      const Move along_x{sx, 0, ax}, along_y{0, sy, ay};
      first = straight_first ? along_x : along_y;
      second = straight_first ? along_y : along_x;
    }
    runs_[0] = first;
    runs_[1] = second;
    skip_empty();
  }
  // The next cell after the current one (the current one at the end).
  Cell peek() const {
    if (run_ >= 2) return c_;
    return Cell{c_.x + runs_[run_].dx, c_.y + runs_[run_].dy};
  }
  void advance() {
    if (run_ >= 2) return;
    c_ = peek();
    --runs_[run_].count;
    skip_empty();
  }

 private:
  struct Move {
    int dx = 0, dy = 0, count = 0;
  };
  void skip_empty() {
    while (run_ < 2 && runs_[run_].count == 0) ++run_;
  }
  Cell c_, b_;
  Move runs_[2];
  int run_ = 0;
};

long long dist2(Cell a, Cell b) {
  const long long dx = a.x - b.x, dy = a.y - b.y;
  return dx * dx + dy * dy;
}

}  // namespace

long ObstacleWalk::default_cap(const Lattice& lat) { return 8L * (lat.width() + lat.height()); }

void ObstacleWalk::clear_joins(const Lattice& lat) {
  const std::size_t n = static_cast<std::size_t>(lat.size());
  if (join_stamp_.size() != n) {
    join_stamp_.assign(n, 0);
    join_mark_.assign(n, -1);
    join_epoch_ = 1;
    return;
  }
  if (++join_epoch_ == 0) {
    std::fill(join_stamp_.begin(), join_stamp_.end(), 0);
    join_epoch_ = 1;
  }
}

void ObstacleWalk::mark_join(const Lattice& lat, Cell c, int mark) {
  if (join_stamp_.size() != static_cast<std::size_t>(lat.size())) clear_joins(lat);
  if (!lat.inside(c)) return;
  const std::size_t i = static_cast<std::size_t>(lat.index(c));
  join_stamp_[i] = join_epoch_;
  join_mark_[i] = mark;
}

int ObstacleWalk::join_mark(const Lattice& lat, Cell c) const {
  if (join_stamp_.size() != static_cast<std::size_t>(lat.size()) || !lat.inside(c)) return -1;
  const std::size_t i = static_cast<std::size_t>(lat.index(c));
  return join_stamp_[i] == join_epoch_ ? join_mark_[i] : -1;
}

bool ObstacleWalk::walk(const Lattice& lat, const CostModel& cost, Cell from, Cell to, Rng& rng, long max_steps,
                        Path& out, int* joined) {
  if (joined != nullptr) *joined = -1;
  const int step = cost.connectivity == Connectivity::Eight ? 1 : 2;
  Cell c = from;
  LegStepper line(c, to, cost.connectivity, rng.bernoulli(0.5));
  bool following = false;  // on an obstacle's boundary
  int hand = 1;            // +1: obstacle on the right (turn left around it); -1: on the left
  int heading = 0;
  Cell hit{};
  int hit_heading = 0;
  long long hit_d2 = 0;
  long boundary_moves = 0;
  for (long moves = 0; moves < max_steps; ++moves) {
    if (c == to) return true;
    Cell next{};
    if (!following) {
      next = line.peek();
      if (!move_allowed(cost, lat, c, next)) {
        // Met an obstacle: follow its boundary, the hand drawn at random.
        following = true;
        hand = rng.bernoulli(0.5) ? 1 : -1;
        const int d0 = direction_of(c, next);
        heading = (d0 + 8 + 2 * hand) % 8;  // the sweep below then starts at d0, the blocked move
        hit = c;
        hit_d2 = dist2(c, to);
        boundary_moves = 0;
      }
    }
    if (following) {
      // Wall following: try the direction a quarter turn towards the obstacle's side first, then
      // sweep away from it until a move is allowed.
      bool moved = false;
      const int first = heading - 2 * hand;
      for (int k = 0; k < 8; k += step) {
        const int d = ((first + hand * k) % 8 + 8) % 8;
        const Cell q{c.x + kDirX[d], c.y + kDirY[d]};
        if (move_allowed(cost, lat, c, q)) {
          next = q;
          heading = d;
          moved = true;
          break;
        }
      }
      if (!moved) return false;  // walled in
      if (boundary_moves == 0) {
        hit_heading = heading;
      } else if (c == hit && heading == hit_heading) {
        return false;  // around the whole boundary once: the target is not reachable this way
      }
      ++boundary_moves;
    }
    out.push_back(next);
    ++steps_taken_;
    c = next;
    if (!following) line.advance();
    if (c == to) return true;
    if (joined != nullptr) {
      const int mark = join_mark(lat, c);
      if (mark >= 0) {
        *joined = mark;
        return true;
      }
    }
    if (following) {
      // Leave the boundary where the line to the target starts with an allowed move from a cell
      // closer to the target than where the obstacle was met.
      if (dist2(c, to) < hit_d2) {
        LegStepper fresh(c, to, cost.connectivity, rng.bernoulli(0.5));
        if (move_allowed(cost, lat, c, fresh.peek())) {
          line = fresh;
          following = false;
        }
      }
    }
  }
  return c == to;
}

}  // namespace dmiasim
