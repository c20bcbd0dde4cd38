#include "planner/clonal/operators.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "lattice/lattice.h"

namespace dmiasim {

void DangerArea::build(const Lattice& lat, std::span<const Cell> points, int radius) {
  width_ = lat.width();
  height_ = lat.height();
  radius_ = radius;
  const std::size_t n = static_cast<std::size_t>(lat.size());
  if (stamp_.size() != n) {
    stamp_.assign(n, 0);
    epoch_ = 0;
  }
  if (++epoch_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    epoch_ = 1;
  }
  points_.assign(points.begin(), points.end());
  const int reach = std::max(0, radius - 1);  // strict inequalities of Definition 3
  for (const Cell p : points) {
    const int x0 = std::max(0, p.x - reach), x1 = std::min(width_ - 1, p.x + reach);
    const int y0 = std::max(0, p.y - reach), y1 = std::min(height_ - 1, p.y + reach);
    for (int y = y0; y <= y1; ++y) {
      std::uint32_t* row = stamp_.data() + static_cast<std::size_t>(y) * width_;
      for (int x = x0; x <= x1; ++x) row[x] = epoch_;
    }
  }
}

namespace {
constexpr std::uint8_t kEnter = 1;  // may be entered (the target is always enterable)
constexpr std::uint8_t kOcc = 2;    // not free: occupied (or outside the lattice)
constexpr std::uint8_t kClear = 4;  // its clearance term is in clear_ (filled when first settled)
}  // namespace

namespace {
std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  std::uint64_t z = h ^ (v + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2));
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
std::uint64_t cell_key(Cell c) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.x)) << 32) | static_cast<std::uint32_t>(c.y);
}
}  // namespace

void Operators::begin_run() {
  if (cache_.size() != kCacheSize) cache_.resize(kCacheSize);
  if (++cache_epoch_ == 0) {
    for (CacheEntry& e : cache_) e.epoch = 0;
    cache_epoch_ = 1;
  }
}

bool Operators::search(Cell from, int in_dir, Cell to, int out_dir, ScoreContext& sc, Path& out,
                       bool skip_first) {
  if (cache_.size() != kCacheSize) begin_run();
  const std::uint64_t key = mix(mix(mix(box_key_, cell_key(from)), cell_key(to)),
                                static_cast<std::uint64_t>((in_dir + 1) * 16 + (out_dir + 1)));
  CacheEntry& slot = cache_[key & (kCacheSize - 1)];
  if (slot.epoch == cache_epoch_ && slot.key == key) {
    if (slot.found) out.insert(out.end(), slot.cells.begin() + (skip_first ? 1 : 0), slot.cells.end());
    return slot.found;
  }
  slot.epoch = cache_epoch_;
  slot.key = key;
  slot.cells.clear();
  ++searches_run_;
  slot.found = search_uncached(from, in_dir, to, out_dir, sc, slot.cells);
  if (slot.found) out.insert(out.end(), slot.cells.begin() + (skip_first ? 1 : 0), slot.cells.end());
  return slot.found;
}

bool Operators::free_route(int from, int to, bool eight, int pw) {
  const std::size_t cells = codes_.size();
  if (flood_stamp_.size() < cells) {
    flood_stamp_.assign(cells, 0);
    flood_epoch_ = 0;
  }
  if (++flood_epoch_ == 0) {
    std::fill(flood_stamp_.begin(), flood_stamp_.end(), 0);
    flood_epoch_ = 1;
  }
  if (codes_[static_cast<std::size_t>(to)] & kOcc) return false;
  const int step = eight ? 1 : 2;
  flood_.clear();
  flood_.push_back(from);
  flood_stamp_[static_cast<std::size_t>(from)] = flood_epoch_;
  for (std::size_t head = 0; head < flood_.size(); ++head) {
    const int p = flood_[head];
    for (int d = 0; d < 8; d += step) {
      const int q = p + kDirY[d] * pw + kDirX[d];
      const std::uint8_t cq = codes_[static_cast<std::size_t>(q)];
      if (cq & kOcc) continue;
      if (q != to && !(cq & kEnter)) continue;
      if ((d & 1) && ((codes_[static_cast<std::size_t>(p + kDirX[d])] |
                       codes_[static_cast<std::size_t>(p + kDirY[d] * pw)]) & kOcc)) {
        continue;  // corner cut
      }
      if (q == to) return true;
      if (flood_stamp_[static_cast<std::size_t>(q)] == flood_epoch_) continue;
      flood_stamp_[static_cast<std::size_t>(q)] = flood_epoch_;
      flood_.push_back(q);
    }
  }
  return false;
}

[[gnu::always_inline]] inline std::int64_t Operators::OpenList::band_of(double f) const {
  const double x = f * per_band_;  // a product by a positive number keeps the order of f
  return x >= 0.0 ? static_cast<std::int64_t>(x) : static_cast<std::int64_t>(std::floor(x));
}

void Operators::OpenList::start(double per_band, const Entry& first) {
  if (ring_.size() != static_cast<std::size_t>(kRing)) ring_.resize(static_cast<std::size_t>(kRing));
  if (in_ring_ > 0) {  // what the last search left when it reached its target
    for (std::int64_t b = cur_ + 1; b <= std::min(top_, cur_ + kRing - 1); ++b) {
      ring_[static_cast<std::size_t>(b & (kRing - 1))].clear();
    }
    in_ring_ = 0;
  }
  far_.clear();
  heap_.clear();
  stack_.clear();
  per_band_ = per_band;
  cur_ = band_of(first.f);
  top_ = cur_;
  stack_.push_back(first);
}

[[gnu::always_inline]] inline void Operators::OpenList::push(const Entry& e) {
  // max(): an entry below the band being drained (rounding, or a heuristic that is not
  // consistent) joins that band, whose heap still gives it its place in the total order.
  const std::int64_t b = std::max(cur_, band_of(e.f));
  if (b == cur_) {
    // An expansion's successors on the same f are deeper than what is queued there, so most go
    // on top of the stack, which stays sorted; the others into the heap beside it.
    if (stack_.empty() || Later{}(stack_.back(), e)) {
      stack_.push_back(e);
    } else {
      heap_.push_back(e);
      std::push_heap(heap_.begin(), heap_.end(), Later{});
    }
  } else if (b - cur_ < kRing) {
    ring_[static_cast<std::size_t>(b & (kRing - 1))].push_back(e);
    ++in_ring_;
    top_ = std::max(top_, b);
  } else {
    if (far_.empty() || b < far_min_) far_min_ = b;
    far_.push_back(e);
  }
}

template <class Stale>
bool Operators::OpenList::advance(Stale stale) {
  std::int64_t next = -1;
  if (in_ring_ > 0) {
    for (std::int64_t b = cur_ + 1; b <= std::min(top_, cur_ + kRing - 1); ++b) {
      if (!ring_[static_cast<std::size_t>(b & (kRing - 1))].empty()) {
        next = b;
        break;
      }
    }
  }
  if (!far_.empty() && (next < 0 || far_min_ <= next)) {
    // The far entries' least band comes first: the ring moves there and takes in what it now spans.
    cur_ = far_min_;
    std::size_t kept = 0;
    std::int64_t least = 0;
    for (const Entry& e : far_) {
      const std::int64_t b = std::max(cur_, band_of(e.f));
      if (b - cur_ < kRing) {
        ring_[static_cast<std::size_t>(b & (kRing - 1))].push_back(e);
        ++in_ring_;
        top_ = std::max(top_, b);
      } else {
        if (kept == 0 || b < least) least = b;
        far_[kept++] = e;
      }
    }
    far_.resize(kept);
    far_min_ = least;
  } else if (next < 0) {
    return false;
  } else {
    cur_ = next;
  }
  std::vector<Entry>& slot = ring_[static_cast<std::size_t>(cur_ & (kRing - 1))];
  in_ring_ -= slot.size();
  stack_.swap(slot);  // stack_ was empty: the slot keeps its buffer for later bands
  stack_.erase(std::remove_if(stack_.begin(), stack_.end(), stale), stack_.end());
  std::sort(stack_.begin(), stack_.end(), Later{});  // the least last: one sort, no heap per entry
  return true;
}

template <class Stale>
bool Operators::OpenList::pop(Entry& out, Stale stale) {
  for (;;) {
    while (heap_.empty() && stack_.empty()) {
      if (!advance(stale)) return false;
    }
    if (heap_.empty() || (!stack_.empty() && Later{}(heap_.front(), stack_.back()))) {
      out = stack_.back();
      stack_.pop_back();
    } else {
      std::pop_heap(heap_.begin(), heap_.end(), Later{});
      out = heap_.back();
      heap_.pop_back();
    }
    if (!stale(out)) return true;
  }
}

bool Operators::search_uncached(Cell from, int in_dir, Cell to, int out_dir, ScoreContext& sc, Path& out) {
  const CostModel& m = sc.cost();
  const int pw = bw_ + 2;  // the box with a ring that is never entered
  auto pidx = [&](Cell c) { return (c.y - by0_ + 1) * pw + (c.x - bx0_ + 1); };
  const int p0 = pidx(from), target = pidx(to);
  const bool eight = m.connectivity == Connectivity::Eight;
  // Without a free route the result is infeasible anyway: search cells only (no turn states),
  // which is 9 times smaller, for the fewest penalties. Turns that cost nothing (w_turn = 0) need
  // no turn states either. Whether a free route exists is asked only when the route found with
  // turn states breaks a rule: a route without violations is itself a free route.
  bool turn_states = m.weights.turn != 0.0;
  std::int64_t end = -1;
  if (turn_states) {
    end = search_states(p0, in_dir < 0 ? kNoDir : in_dir, target, out_dir, true, sc);
    if (end < 0 || route_violations(end, pw) > 0) turn_states = free_route(p0, target, eight, pw);
  }
  if (!turn_states) end = search_states(p0, kNoDir, target, out_dir, false, sc);
  if (end < 0) return false;
  const std::size_t mark = out.size();
  for (std::int64_t s = end; s >= 0; s = nodes_[static_cast<std::size_t>(s)].parent) {
    const int p = static_cast<int>(s / 9);
    out.push_back(Cell{bx0_ - 1 + p % pw, by0_ - 1 + p / pw});
  }
  std::reverse(out.begin() + static_cast<std::ptrdiff_t>(mark), out.end());
  return true;
}

int Operators::route_violations(std::int64_t end_state, int pw) const {
  int viol = 0;
  const std::uint8_t* code = codes_.data();
  for (std::int64_t s = end_state; nodes_[static_cast<std::size_t>(s)].parent >= 0;
       s = nodes_[static_cast<std::size_t>(s)].parent) {
    const int q = static_cast<int>(s / 9);
    const int p = nodes_[static_cast<std::size_t>(s)].parent / 9;
    if (code[q] & kOcc) ++viol;
    const int dx = q % pw - p % pw, dy = q / pw - p / pw;
    if (dx != 0 && dy != 0 && ((code[p + dx] | code[p + dy * pw]) & kOcc)) ++viol;  // corner cut
  }
  return viol;
}

Operators::SearchCosts Operators::search_costs(const ScoreContext& sc) const {
  const CostModel& m = sc.cost();
  SearchCosts c;
  c.eight = m.connectivity == Connectivity::Eight;
  c.distance = m.weights.distance;
  c.turn = m.weights.turn;
  c.clearance = m.weights.clearance;
  c.penalty = sc.penalty();
  c.diag_extra = (m.metric == Metric::Octile) ? (move_length(m, 1) - 1.0) : 0.0;
  for (int d = 0; d < 8; ++d) c.move[d] = c.distance * move_length(m, d);
  return c;
}

double Operators::cell_costs_to(int start, int d0, int target, int out_dir, bool turn_states, const SearchCosts& k,
                                ScoreContext& sc) {
  const int pw = bw_ + 2, ph = bh_ + 2;
  const std::size_t cells = static_cast<std::size_t>(pw) * ph;
  if (h_stamp_.size() < cells) {
    h_.resize(cells);
    toward_.resize(cells);
    h_stamp_.assign(cells, 0);
    h_epoch_ = 0;
  }
  // Two stamps per search: epoch (reached: h_ an upper bound) and epoch + 1 (settled: h_ exact).
  h_epoch_ += 2;
  if (h_epoch_ < 2) {
    std::fill(h_stamp_.begin(), h_stamp_.end(), 0);
    h_epoch_ = 2;
  }
  const std::uint32_t reached = h_epoch_, settled = h_epoch_ + 1;
  const int dir_step = k.eight ? 1 : 2;
  int offset[8];
  for (int d = 0; d < 8; ++d) offset[d] = kDirY[d] * pw + kDirX[d];
  const int sx = start % pw, sy = start / pw;
  // Backward A* towards `start` over cells, its heuristic the distance part of F to the start
  // (consistent), so every cell it settles has its exact cost to the target.
  auto to_start = [&](int x, int y) {
    const int ax = std::abs(x - sx), ay = std::abs(y - sy);
    return k.distance * (k.eight ? std::max(ax, ay) + k.diag_extra * std::min(ax, ay) : double(ax + ay));
  };
  std::uint8_t* code = codes_.data();
  double* clear = clear_.data();
  // The arrays in locals: the stores below would otherwise make the compiler read the vectors'
  // pointers again after each.
  double* const hv = h_.data();
  std::uint32_t* const hs = h_stamp_.data();
  int* const tw = toward_.data();
  hv[static_cast<std::size_t>(target)] = 0.0;
  hs[static_cast<std::size_t>(target)] = reached;
  tw[static_cast<std::size_t>(target)] = -1;
  // The open list's order: least key, then the larger cost to the target (nearer the start).
  cell_open_.start(1.0 / (k.distance > 0.0 ? k.distance : 1.0),
                   {to_start(target % pw, target / pw), 0.0, static_cast<std::uint32_t>(target)});
  double bound = std::numeric_limits<double>::infinity(), stop_key = bound;
  Entry e;
  const auto stale = [&](const Entry& x) {  // settled already, or reached again more cheaply
    return hs[x.state] == settled || x.g > hv[x.state];
  };
  while (cell_open_.pop(e, stale)) {
    if (e.f > stop_key) break;
    const int c = static_cast<int>(e.state);
    const auto q = static_cast<std::size_t>(c);
    hs[q] = settled;
    if (c == start) {
      bound = route_cost(start, d0, out_dir, turn_states, k);
      // Every cell a route cheaper than `bound` passes has key <= bound (its cost from the start
      // is at least the distance part of F), so the cells settled by then are all it needs.
      stop_key = bound + kBoundSlack * std::max(1.0, bound);
      continue;  // nothing moves into the start
    }
    // Only settled cells are ever entered, by this pass and by the search: their clearance term
    // is read here, once per box, not for every cell of the box.
    if (!(code[c] & kClear)) {
      clear[c] = sc.clearance(Cell{bx0_ - 1 + c % pw, by0_ - 1 + c / pw});
      code[c] |= kClear;
    }
    const double hq = e.g;
    const int cx = c % pw, cy = c / pw;
    // What entering c costs besides the move's length, the same for every move into it; the sums
    // below are SearchCosts::enter()'s, in its order, so the costs are its to the bit.
    const double into_c = k.clearance * clear[c];
    const double occupied_c = (code[c] & kOcc) ? k.penalty : 0.0;
    // Moves p -> c: c may be entered (or is the target), p is a cell the search may leave.
    for (int d = 0; d < 8; d += dir_step) {
      const int p = c - offset[d];
      if (p == target || (p != start && !(code[p] & kEnter))) continue;
      const auto pi = static_cast<std::size_t>(p);
      const std::uint32_t stamp = hs[pi];
      if (stamp == settled) continue;
      double step = k.move[d] + into_c + occupied_c;
      if ((d & 1) && ((code[p + kDirX[d]] | code[p + kDirY[d] * pw]) & kOcc)) step += k.penalty;  // corner cut
      const double ng = hq + step;
      if (stamp == reached && hv[pi] <= ng) continue;
      hs[pi] = reached;
      hv[pi] = ng;
      tw[pi] = c;
      cell_open_.push({ng + to_start(cx - kDirX[d], cy - kDirY[d]), ng, static_cast<std::uint32_t>(p)});
    }
  }
  return bound;
}

double Operators::route_cost(int start, int d0, int out_dir, bool turn_states, const SearchCosts& k) const {
  // From each cell, on to a neighbour that keeps the exact cost over cells (a cheapest route
  // over cells), going straight on where one does: fewer turns, a tighter bound.
  const int pw = bw_ + 2;
  const int dir_step = k.eight ? 1 : 2;
  const std::uint8_t* code = codes_.data();
  const double* clear = clear_.data();
  const std::uint32_t settled = h_epoch_ + 1;
  double g = 0.0;
  int d_in = d0;
  for (int p = start; toward_[static_cast<std::size_t>(p)] >= 0;) {
    int q = toward_[static_cast<std::size_t>(p)];
    int d = direction_of(Cell{p % pw, p / pw}, Cell{q % pw, q / pw});
    double step = k.enter(code, clear, p, q, d, pw);
    if (d_in != kNoDir && d != d_in) {
      const int ahead = p + kDirY[d_in] * pw + kDirX[d_in];
      if (h_stamp_[static_cast<std::size_t>(ahead)] == settled && (code[ahead] & kEnter) &&
          toward_[static_cast<std::size_t>(ahead)] >= 0 && (d_in % dir_step) == 0 &&
          h_[static_cast<std::size_t>(ahead)] < h_[static_cast<std::size_t>(p)]) {  // no cycle
        const double straight = k.enter(code, clear, p, ahead, d_in, pw);
        if (straight + h_[static_cast<std::size_t>(ahead)] <= step + h_[static_cast<std::size_t>(q)]) {
          q = ahead;
          d = d_in;
          step = straight;
        }
      }
    }
    g += step + (d_in != kNoDir && d_in != d ? k.turn : 0.0);
    if (toward_[static_cast<std::size_t>(q)] < 0 && out_dir >= 0 && out_dir != d) g += k.turn;
    d_in = turn_states ? d : kNoDir;
    p = q;
  }
  return g;
}

std::int64_t Operators::search_states(int p0, int d0, int target, int out_dir, bool turn_states, ScoreContext& sc) {
  // The inner loop compiled per connectivity and state space: the direction loop unrolls.
  const bool eight = sc.cost().connectivity == Connectivity::Eight;
  if (eight) {
    return turn_states ? search_states_in<true, true>(p0, d0, target, out_dir, sc)
                       : search_states_in<true, false>(p0, d0, target, out_dir, sc);
  }
  return turn_states ? search_states_in<false, true>(p0, d0, target, out_dir, sc)
                     : search_states_in<false, false>(p0, d0, target, out_dir, sc);
}

template <bool kEight, bool kTurns>
std::int64_t Operators::search_states_in(int p0, int d0, int target, int out_dir, ScoreContext& sc) {
  constexpr bool turn_states = kTurns;
  const SearchCosts k = search_costs(sc);
  // The exact cost over cells to the target (the heuristic), and the cost of the route it
  // follows from p0 (a bound: no route the search returns costs more).
  const double bound = cell_costs_to(p0, d0, target, out_dir, turn_states, k, sc);
  if (!(bound < std::numeric_limits<double>::infinity())) return -1;  // nothing connects
  const double prune = bound + kBoundSlack * std::max(1.0, bound);
  const int pw = bw_ + 2, ph = bh_ + 2;
  const std::size_t states = static_cast<std::size_t>(pw) * ph * 9;
  if (nodes_.size() < states) {
    nodes_.resize(states);
    for (Node& n : nodes_) n.stamp = 0;
    least_expanded_.assign(states / 9, {});
    epoch_ = 0;
  }
  if (++epoch_ == 0) {
    for (Node& n : nodes_) n.stamp = 0;
    for (CellLeast& c : least_expanded_) c.stamp = 0;
    epoch_ = 1;
  }
  CellLeast* least = least_expanded_.data();
  const std::uint32_t epoch = epoch_;
  Node* node = nodes_.data();
  constexpr int dir_step = kEight ? 1 : 2;
  const double wt = k.turn;
  int offset[8];
  for (int d = 0; d < 8; ++d) offset[d] = kDirY[d] * pw + kDirX[d];
  const int tx = target % pw, ty = target / pw;
  const std::uint32_t settled = h_epoch_ + 1;
  const double* exact = h_.data();
  const std::uint32_t* exact_stamp = h_stamp_.data();
  // Admissible: the exact cost over cells, plus one turn when the target is not straight ahead
  // along the incoming direction (a route that never turns cannot reach it).
  auto h = [&](int c, int x, int y, int d) {
    double v = exact[c];
    if (d != kNoDir && c != target) {
      const int ddx = tx - x, ddy = ty - y;
      const int n = std::max(std::abs(ddx), std::abs(ddy));
      if (ddx != n * kDirX[d] || ddy != n * kDirY[d]) v += wt;
    }
    return v;
  };
  const auto s0 = static_cast<std::uint32_t>(p0 * 9 + d0);
  node[s0] = {0.0, -1, epoch};
  // Bands of one unit move's distance term (when it costs anything).
  open_.start(1.0 / (k.distance > 0.0 ? k.distance : 1.0), {h(p0, p0 % pw, p0 / pw, d0), 0.0, s0});
  const std::uint8_t* code = codes_.data();
  const double* clear = clear_.data();
  Entry e;
  // Stale: reached again more cheaply, or (turn states) dominated: another direction of its cell
  // was expanded with a g lower by more than a turn, which gave every successor of this state a g
  // no higher than this one would (the same move from there costs at most one turn more) or saw
  // it pruned at a lower f; the margin covers the rounding of the sums. Dropped before a band's
  // sort and skipped when popped, it changes nothing. Not the target: it ends the search.
  const auto stale = [&](const Entry& x) {
    if (x.g > node[x.state].g) return true;
    if constexpr (kTurns) {
      const std::uint32_t c = x.state / 9;
      const CellLeast& cl = least[c];
      return static_cast<int>(c) != target && cl.stamp == epoch && cl.g < x.g - wt - 1e-9 * (1.0 + x.g);
    }
    return false;
  };
  while (open_.pop(e, stale)) {
    const int p = static_cast<int>(e.state / 9);
    if (p == target) return e.state;
    if constexpr (kTurns) {
      CellLeast& cl = least[p];  // not dominated (stale() says): the least expanded g of its cell
      if (cl.stamp != epoch || e.g < cl.g) cl = {e.g, epoch};
    }
    const int d_in = static_cast<int>(e.state % 9);
    const int px = p % pw, py = p / pw;
    for (int d = 0; d < 8; d += dir_step) {
      const int q = p + offset[d];
      if (q != target && !(code[q] & kEnter)) continue;
      // A cell the cell pass did not settle lies on no route cheaper than the bound.
      if (exact_stamp[q] != settled) continue;
      double cost = k.enter(code, clear, p, q, d, pw) + (d_in != kNoDir && d_in != d ? wt : 0.0);
      if (q == target && out_dir >= 0 && out_dir != d) cost += wt;  // the fixed move after `to` turns
      const int dq = turn_states ? d : kNoDir;
      const double ng = e.g + cost;
      // The turn term of h is not negative and a sum rounds monotonically: past the bound already
      // without it, past the bound with it.
      if (ng + exact[q] > prune) continue;
      const double f = ng + h(q, px + kDirX[d], py + kDirY[d], dq);
      if (f > prune) continue;  // costs more than a route already known
      if constexpr (kTurns) {
        // Dominated when it would be popped (the least expanded g of a cell only falls): it would
        // change nothing then, so it is neither recorded nor queued. Not the target: it ends the search.
        const CellLeast& cq = least[q];
        if (q != target && cq.stamp == epoch && cq.g < ng - wt - 1e-9 * (1.0 + ng)) continue;
      }
      const auto ns = static_cast<std::uint32_t>(q * 9 + dq);
      Node& nq = node[ns];
      if (nq.stamp == epoch && nq.g <= ng) continue;
      nq = {ng, static_cast<std::int32_t>(e.state), epoch};
      open_.push({f, ng, ns});
    }
  }
  return -1;
}

bool Operators::reconnect(std::span<const Cell> path, int a, int b, Cell anchor, Cell anchor2, int radius,
                          MutationScope scope, const DangerArea& area, ScoreContext& sc, Rng& rng,
                          Path& segment, bool allow_via) {
  const Lattice& lat = sc.lattice();
  const int n = static_cast<int>(path.size());
  assert(0 <= a && a < b && b < n);
  const Cell ca = path[a], cb = path[b];
  if (!lat.inside(ca) || !lat.inside(cb)) return false;
  // The box around the anchors, grown to hold path[a..b], clipped to the lattice.
  int x0 = std::min(anchor.x, anchor2.x) - radius, x1 = std::max(anchor.x, anchor2.x) + radius;
  int y0 = std::min(anchor.y, anchor2.y) - radius, y1 = std::max(anchor.y, anchor2.y) + radius;
  for (int i = a; i <= b; ++i) {
    x0 = std::min(x0, path[i].x);
    x1 = std::max(x1, path[i].x);
    y0 = std::min(y0, path[i].y);
    y1 = std::max(y1, path[i].y);
  }
  x0 = std::max(0, x0);
  y0 = std::max(0, y0);
  x1 = std::min(lat.width() - 1, x1);
  y1 = std::min(lat.height() - 1, y1);
  bx0_ = x0;
  by0_ = y0;
  bw_ = x1 - x0 + 1;
  bh_ = y1 - y0 + 1;
  const int pw = bw_ + 2, ph = bh_ + 2;
  codes_.assign(static_cast<std::size_t>(pw) * ph, kOcc);  // the ring: never entered
  if (clear_.size() < codes_.size()) clear_.resize(codes_.size());  // filled as cells are settled
  const bool whole = scope != MutationScope::DangerArea;
  // Raw pointers: the byte stores below may alias anything, so the compiler would otherwise read
  // the lattice's and the area's arrays (and the area's epoch) again for every cell.
  const std::uint8_t* const occ = lat.occupancy().data();
  const std::uint32_t* const in_area = whole ? nullptr : area.stamps();
  const std::uint32_t area_epoch = area.epoch();
  for (int y = y0; y <= y1; ++y) {
    std::uint8_t* const row = codes_.data() + static_cast<std::size_t>(y - y0 + 1) * pw + 1;
    const std::size_t row_index = static_cast<std::size_t>(lat.index({0, y}));  // the box lies in the lattice
    for (int x = x0; x <= x1; ++x) {
      const std::size_t i = row_index + static_cast<std::size_t>(x);
      const std::uint8_t enter = (whole || in_area[i] == area_epoch) ? kEnter : 0;
      row[x - x0] = static_cast<std::uint8_t>(enter | (occ[i] != 0 ? kOcc : 0));
    }
  }
  // Kept cells (index <= a or > b) may not be entered: the new part cannot loop with the rest.
  auto code_at = [&](Cell c) -> std::uint8_t& {
    return codes_[static_cast<std::size_t>(c.y - y0 + 1) * pw + (c.x - x0 + 1)];
  };
  // The search depends on the box and on which of its cells are blocked (a set: xor of keys).
  std::uint64_t blocked = 0;
  auto block = [&](Cell c) {
    if (c.x >= x0 && c.y >= y0 && c.x <= x1 && c.y <= y1) {
      code_at(c) &= static_cast<std::uint8_t>(~kEnter);
      blocked ^= mix(0, cell_key(c));
    }
  };
  for (int i = 0; i <= a; ++i) block(path[i]);
  for (int i = b + 1; i < n; ++i) block(path[i]);
  box_key_ = mix(mix(mix(blocked, cell_key({x0, y0})), cell_key({x1, y1})), static_cast<std::uint64_t>(scope));

  const int in_dir = a >= 1 ? direction_of(path[a - 1], ca) : -1;
  const int out_dir = b + 1 < n ? direction_of(cb, path[b + 1]) : -1;
  segment.clear();
  bool found = false;
  if (allow_via && rng.bernoulli(0.5)) {
    // Through a random free via cell of the box: a different route than the direct optimum.
    for (int attempt = 0; attempt < 4 && !found; ++attempt) {
      const Cell v{rng.uniform_int(x0, x1), rng.uniform_int(y0, y1)};
      if (v == ca || v == cb) continue;
      const std::uint8_t cv = code_at(v);
      if (!(cv & kEnter) || (cv & kOcc)) continue;
      if (!search(ca, in_dir, v, -1, sc, segment, false)) {
        segment.clear();
        continue;
      }
      const int in2 = direction_of(segment[segment.size() - 2], segment.back());
      if (!search(v, in2, cb, out_dir, sc, segment, true)) {
        segment.clear();
        continue;
      }
      found = true;
    }
  }
  if (!found) found = search(ca, in_dir, cb, out_dir, sc, segment, false);
  if (!found) return false;
  remove_loops(segment, lat.width(), lat.height(), seen_);
  return true;
}

namespace {

// Definition 4 inside the danger area: only cells in the area may be replaced, so the cut [a, b]
// around index j stops at the first cell outside it on either side.
void clip_to_area(const Path& p, int j, const DangerArea& area, int& a, int& b) {
  for (int i = j - 1; i > a; --i) {
    if (!area.contains(p[static_cast<std::size_t>(i)])) {
      a = i;
      break;
    }
  }
  for (int i = j + 1; i < b; ++i) {
    if (!area.contains(p[static_cast<std::size_t>(i)])) {
      b = i;
      break;
    }
  }
}

}  // namespace

bool Operators::mutate_repair(Antibody& ab, MutationScope scope, int radius, const DangerArea& area,
                              ScoreContext& sc, Rng& rng) {
  const Lattice& lat = sc.lattice();
  const Path& p = ab.path;
  const int n = static_cast<int>(p.size());
  if (n < 2) return false;
  const int r = std::max(1, radius);
  int j = -1, j2 = -1;  // j <= j2: the segment runs from before j to after j2
  if (scope == MutationScope::DangerArea) {
    // Definition 4: anchor at points of the antibody that are 1 (occupied) in the area; once
    // there are none, at any of its cells in the area, so a feasible antibody keeps improving.
    // A second anchor j2 in [j, j+2R] lets the ranges [j-R, j+R] of neighbouring danger points
    // join into one segment (a block usually covers several consecutive path cells).
    bool occupied_mode = true;
    auto is_anchor = [&](int k) {
      return area.contains(p[k]) && (!occupied_mode || (k >= 1 && lat.occupied(p[k])));
    };
    // One pass over the path: the occupied anchors are drawn from as they come; the indices in
    // the area are kept, so that without occupied anchors the draw among them (the same draws in
    // the same order) does not walk the whole path again.
    int count = 0;
    in_area_.clear();
    for (int k = 0; k < n; ++k) {
      if (!area.contains(p[k])) continue;
      in_area_.push_back(k);
      if (k >= 1 && lat.occupied(p[k]) && rng.uniform_int(0, count++) == 0) j = k;
    }
    if (count == 0) {
      occupied_mode = false;
      for (const int k : in_area_) {
        if (rng.uniform_int(0, count++) == 0) j = k;
      }
    }
    if (count == 0) return false;
    count = 0;
    for (int k = j; k < n && k <= j + 2 * r; ++k) {
      if (is_anchor(k) && rng.uniform_int(0, count++) == 0) j2 = k;
    }
  } else {
    j = j2 = rng.uniform_int(0, n - 1);
  }
  // Definition 4's index range [j-R, j+R] (joined with [j2-R, j2+R]).
  int a = std::max(0, j - rng.uniform_int(1, r));
  int b = std::min(n - 1, j2 + rng.uniform_int(1, r));
  if (scope == MutationScope::DangerArea) clip_to_area(p, j, area, a, b);
  if (b <= a) return false;
  if (!reconnect(p, a, b, p[j], p[std::min(j2, b)], r, scope, area, sc, rng, segment_)) return false;
  if (segment_unchanged(p, a, b)) return false;
  build_spliced(p, a, b);
  take_spliced(ab, a, b, sc);
  return true;
}

bool Operators::segment_unchanged(const Path& p, int a, int b) const {
  return static_cast<int>(segment_.size()) == b - a + 1 && std::equal(segment_.begin(), segment_.end(), p.begin() + a);
}

void Operators::build_spliced(const Path& p, int a, int b) {
  spliced_.assign(p.begin(), p.begin() + a);
  spliced_.insert(spliced_.end(), segment_.begin(), segment_.end());
  spliced_.insert(spliced_.end(), p.begin() + b + 1, p.end());
}

void Operators::take_spliced(Antibody& ab, int a, int b, ScoreContext& sc) {
  // Only the moves into path[a+1 .. b+1] changed (the move after the segment included).
  const ScoreContext::MoveScore before = sc.moves(ab.path, a + 1, b + 1);
  const int new_b = a + static_cast<int>(segment_.size()) - 1;
  const ScoreContext::MoveScore after = sc.moves(spliced_, a + 1, new_b + 1);
  ab.path.swap(spliced_);
  ab.f += after.f - before.f;
  ab.violations += after.violations - before.violations;
  ab.affinity = ab.f + sc.penalty() * ab.violations;
  sc.count_incremental();
}

bool Operators::splice_area(Antibody& ab, int radius, const DangerArea& area, ScoreContext& sc, Rng& rng) {
  const Path& p = ab.path;
  const int n = static_cast<int>(p.size());
  if (n < 2) return false;
  int first = -1, last = -1;
  for (int k = 1; k < n; ++k) {
    if (area.contains(p[k])) {
      if (first < 0) first = k;
      last = k;
    }
  }
  if (first < 0) return false;
  const int a = first - 1, b = std::min(n - 1, last + 1);
  if (b <= a) return false;
  begin_run();  // a new solve: what an earlier lattice answered must not be reused
  if (!reconnect(p, a, b, p[first], p[last], std::max(1, radius), MutationScope::DangerArea, area, sc, rng,
                 segment_, false)) {
    return false;
  }
  if (segment_unchanged(p, a, b)) return false;
  build_spliced(p, a, b);
  take_spliced(ab, a, b, sc);
  ab.hash = path_hash(ab.path);
  return true;
}

bool Operators::mutate_stochastic(Antibody& ab, MutationScope scope, int radius, const DangerArea& area,
                                  ScoreContext& sc, Rng& rng, const StochasticRule& rule) {
  const Lattice& lat = sc.lattice();
  const CostModel& cost = sc.cost();
  const Connectivity conn = cost.connectivity;
  const Path& p = ab.path;
  const int n = static_cast<int>(p.size());
  if (n < 2) return false;
  const int r = std::max(1, radius);
  const bool danger = scope == MutationScope::DangerArea;
  const bool in_area_only = danger && rule.confine_to_area;
  // The danger index j. Definition 4: "the value of point p_j is 1" (occupied), inside the area.
  // Once the antibody has no such point it is feasible there, and Steps 4-7 go on improving it
  // until g*: then j is any of its cells in the area (the paper is silent; this keeps the
  // mutation anchored in the area, as Definition 4 asks). AIS-PP: j anywhere ("the area of the
  // mutation operator was the whole path").
  int j = -1;
  if (danger || scope == MutationScope::WholeAntibody) {
    const bool whole = !danger;  // WholeAntibody: every cell of the antibody counts as in the area
    int count = 0;
    for (int k = 1; k < n; ++k) {
      if ((whole || area.contains(p[k])) && lat.occupied(p[k]) && rng.uniform_int(0, count++) == 0) j = k;
    }
    if (count == 0) {
      for (int k = 0; k < n; ++k) {
        if ((whole || area.contains(p[k])) && rng.uniform_int(0, count++) == 0) j = k;
      }
    }
    if (count == 0) return false;
  } else {
    j = rng.uniform_int(0, n - 1);
  }
  // Cut points in Definition 4's index range [j-R, j+R], on either side of j.
  int a = std::max(0, j - rng.uniform_int(1, r));
  int b = std::min(n - 1, j + rng.uniform_int(1, r));
  if (in_area_only) clip_to_area(p, j, area, a, b);
  if (rule.walk && !in_area_only) {
    // A walk cannot leave or enter an obstacle: a cut point inside one moves along the path to the
    // nearest free cell outside it (path[0] is the robot's cell; the goal is free).
    while (a > 0 && !lat.free(p[a])) --a;
    while (b < n - 1 && !lat.free(p[b])) ++b;
  }
  if (b <= a) return false;
  // A random free via cell in the square |x - x_j| < R, |y - y_j| < R around p_j (Definition 3's
  // square; confined to the area: also inside it). A few draws; none free: no mutation.
  // With walks, half the mutations go direct (the via cell is path[a] itself): the stretch is then
  // the one walk path[a] -> path[b], which straightens what a via cell would bend.
  const Cell cj = p[j];
  const int reach = r - 1;
  Cell via = p[a];
  bool have_via = rule.walk && rng.bernoulli(0.5);
  for (int attempt = 0; attempt < kViaDraws && !have_via; ++attempt) {
    via = {rng.uniform_int(cj.x - reach, cj.x + reach), rng.uniform_int(cj.y - reach, cj.y + reach)};
    have_via = lat.free(via) && (!in_area_only || area.contains(via));
  }
  if (!have_via) return false;
  segment_.clear();
  segment_.push_back(p[a]);
  if (rule.walk) {
    // path[a] -> via -> the old path: the second walk stops on path[b] or on any kept cell after
    // it, whichever it meets first (the cut then ends there).
    const long cap = ObstacleWalk::default_cap(lat);
    if (!walker_.walk(lat, cost, p[a], via, rng, cap, segment_)) return false;
    walker_.clear_joins(lat);
    // Confined to the area, the cells after b must stay: the walk must end on path[b] itself.
    for (int k = b; k < (in_area_only ? b + 1 : n); ++k) walker_.mark_join(lat, p[k], k);
    int joined = -1;
    if (!walker_.walk(lat, cost, via, p[b], rng, cap, segment_, &joined)) return false;
    if (joined >= 0) b = joined;
  } else {
    // cut -> via -> cut by lattice lines (Bresenham; 4-connected: x then y). They may cross
    // obstacles: the antibody then carries the eq. 3 penalty and selection removes it.
    segment_ = straight_line(p[a], via, conn);
    leg_ = straight_line(via, p[b], conn);
    segment_.insert(segment_.end(), leg_.begin() + 1, leg_.end());
  }
  if (in_area_only) {
    for (std::size_t i = 1; i + 1 < segment_.size(); ++i) {
      if (!area.contains(segment_[i])) return false;  // left the area: not a danger mutation here
    }
  }
  if (segment_unchanged(p, a, b)) return false;
  build_spliced(p, a, b);
  const std::size_t unlooped = spliced_.size();
  remove_loops(spliced_, lat.width(), lat.height(), seen_);
  if (spliced_.size() == unlooped) {
    take_spliced(ab, a, b, sc);
    return true;
  }
  // A loop with the kept part was cut. Confined to the area: the new cells all lie in the area, so
  // the cells outside it are a subsequence of the old ones; the same count means none was cut.
  if (in_area_only) {
    auto outside = [&](const Path& q) {
      return std::count_if(q.begin(), q.end(), [&](Cell c) { return !area.contains(c); });
    };
    if (outside(spliced_) != outside(p)) return false;
  }
  if (spliced_ == p) return false;
  ab.path.swap(spliced_);
  sc.score(ab);
  return true;
}

bool Operators::crossover(Antibody& x, Antibody& y, MutationScope scope, const DangerArea& area,
                          ScoreContext& sc, Rng& rng, bool confine_to_area) {
  const Lattice& lat = sc.lattice();
  const int nx = static_cast<int>(x.path.size()), ny = static_cast<int>(y.path.size());
  if (nx < 3 || ny < 3) return false;
  const std::size_t cells = static_cast<std::size_t>(lat.size());
  if (pos_stamp_.size() != cells) {
    pos_stamp_.assign(cells, 0);
    pos_.assign(cells, 0);
    pos_epoch_ = 0;
  }
  if (++pos_epoch_ == 0) {
    std::fill(pos_stamp_.begin(), pos_stamp_.end(), 0);
    pos_epoch_ = 1;
  }
  // DangerArea: the children must keep every cell outside the area, so the cut must come after
  // as many outside cells in x as in y (else a tail swap could skip or repeat a stretch of them).
  const bool danger = scope == MutationScope::DangerArea;
  outside_before_.resize(static_cast<std::size_t>(ny));
  int outside = 0;
  for (int q = 0; q + 1 < ny; ++q) {
    const Cell c = y.path[q];
    outside_before_[static_cast<std::size_t>(q)] = outside;
    if (danger && !area.contains(c)) ++outside;
    if (q == 0 || !lat.inside(c)) continue;
    pos_stamp_[lat.index(c)] = pos_epoch_;
    pos_[lat.index(c)] = q;
  }
  int count = 0, cut_x = -1, cut_y = -1;
  outside = danger && !area.contains(x.path[0]) ? 1 : 0;
  for (int p = 1; p + 1 < nx; ++p) {
    const Cell c = x.path[p];
    const int outside_before_p = outside;
    if (danger && !area.contains(c)) ++outside;
    if (!lat.inside(c) || pos_stamp_[lat.index(c)] != pos_epoch_) continue;
    if (danger && !area.contains(c)) continue;
    const int q = pos_[lat.index(c)];
    if (danger && confine_to_area && outside_before_[static_cast<std::size_t>(q)] != outside_before_p) continue;
    if (x.path[p + 1] == y.path[q + 1]) continue;  // same next cell: swapping changes nothing here
    if (rng.uniform_int(0, count++) == 0) {
      cut_x = p;
      cut_y = q;
    }
  }
  if (count == 0) return false;
  // Children: x's head + y's tail, and y's head + x's tail.
  spliced_.assign(x.path.begin(), x.path.begin() + cut_x + 1);
  spliced_.insert(spliced_.end(), y.path.begin() + cut_y + 1, y.path.end());
  leg_.assign(y.path.begin(), y.path.begin() + cut_y + 1);
  leg_.insert(leg_.end(), x.path.begin() + cut_x + 1, x.path.end());
  remove_loops(spliced_, lat.width(), lat.height(), seen_);
  remove_loops(leg_, lat.width(), lat.height(), seen_);
  x.path.swap(spliced_);
  y.path.swap(leg_);
  sc.score(x);
  sc.score(y);
  return true;
}

void clone_counts(std::span<const double> fitness, int total, std::vector<int>& counts) {
  const std::size_t n = fitness.size();
  counts.assign(n, 0);
  if (n == 0 || total <= 0) return;
  double sum = 0.0;
  for (const double f : fitness) sum += std::max(0.0, f);
  std::vector<std::pair<double, std::size_t>> remainder(n);
  int given = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double share = sum > 0.0 ? total * std::max(0.0, fitness[i]) / sum : double(total) / double(n);
    const double whole = std::floor(share);
    counts[i] = static_cast<int>(whole);
    given += counts[i];
    remainder[i] = {share - whole, i};
  }
  // Largest remainder first; ties to the earlier (better ranked) antibody.
  std::sort(remainder.begin(), remainder.end(), [](const auto& u, const auto& v) {
    return u.first != v.first ? u.first > v.first : u.second < v.second;
  });
  for (std::size_t k = 0; given < total; k = (k + 1) % n, ++given) ++counts[remainder[k].second];
}

}  // namespace dmiasim
