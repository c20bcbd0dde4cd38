#include "planner/clonal/operators.h"

#include <algorithm>
#include <cassert>
#include <cmath>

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

bool Operators::search(Cell from, int in_dir, Cell to, int out_dir, ScoreContext& sc, Path& out,
                       bool skip_first) {
  const Lattice& lat = sc.lattice();
  const CostModel& m = sc.cost();
  const std::size_t states = static_cast<std::size_t>(bw_) * bh_ * 9;
  if (stamp_.size() < states) {
    g_.resize(states);
    parent_.resize(states);
    stamp_.assign(states, 0);
    epoch_ = 0;
  }
  if (++epoch_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    epoch_ = 1;
  }
  auto in_box = [&](Cell c) {
    return c.x >= bx0_ && c.y >= by0_ && c.x < bx0_ + bw_ && c.y < by0_ + bh_;
  };
  auto local = [&](Cell c) { return (c.y - by0_) * bw_ + (c.x - bx0_); };
  auto cell_of = [&](int li) { return Cell{bx0_ + li % bw_, by0_ + li / bw_}; };
  // Ties: lower f first, then the deeper entry, then the lower state, for a fixed order.
  const auto later = [](const Entry& x, const Entry& y) {
    if (x.f != y.f) return x.f > y.f;
    if (x.g != y.g) return x.g < y.g;
    return x.state > y.state;
  };
  const int dir_step = m.connectivity == Connectivity::Eight ? 1 : 2;
  const double wd = m.weights.distance, wt = m.weights.turn, wc = m.weights.clearance;
  const double penalty = sc.penalty();

  heap_.clear();
  const auto s0 = static_cast<std::uint32_t>(local(from) * 9 + (in_dir < 0 ? kNoDir : in_dir));
  stamp_[s0] = epoch_;
  g_[s0] = 0.0;
  parent_[s0] = -1;
  heap_.push_back({heuristic(m, from, to), 0.0, s0});
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    const Entry e = heap_.back();
    heap_.pop_back();
    if (e.g > g_[e.state]) continue;  // stale entry
    const int li = static_cast<int>(e.state / 9);
    const Cell c = cell_of(li);
    if (c == to) {
      const std::size_t mark = out.size();
      for (std::int32_t s = static_cast<std::int32_t>(e.state); s >= 0; s = parent_[static_cast<std::size_t>(s)]) {
        out.push_back(cell_of(s / 9));
      }
      std::reverse(out.begin() + static_cast<std::ptrdiff_t>(mark), out.end());
      if (skip_first) out.erase(out.begin() + static_cast<std::ptrdiff_t>(mark));
      return true;
    }
    const int d_in = static_cast<int>(e.state % 9);
    for (int d = 0; d < 8; d += dir_step) {
      const Cell q{c.x + kDirX[d], c.y + kDirY[d]};
      if (!in_box(q)) continue;
      const int lq = local(q);
      if (q != to && !enterable_[static_cast<std::size_t>(lq)]) continue;
      // The move's eq. 3 cost (as step_cost) plus the penalty for what makes it infeasible.
      double cost = wd * move_length(m, d) + (d_in != kNoDir && d_in != d ? wt : 0.0) + wc * sc.near(q);
      int viol = lat.occupied(q) ? 1 : 0;
      if ((d & 1) && (!lat.free(Cell{q.x, c.y}) || !lat.free(Cell{c.x, q.y}))) ++viol;  // corner cut
      cost += penalty * viol;
      if (q == to && out_dir >= 0 && out_dir != d) cost += wt;  // the fixed move after `to` turns
      const auto ns = static_cast<std::uint32_t>(lq * 9 + d);
      const double ng = e.g + cost;
      if (stamp_[ns] == epoch_ && g_[ns] <= ng) continue;
      stamp_[ns] = epoch_;
      g_[ns] = ng;
      parent_[ns] = static_cast<std::int32_t>(e.state);
      heap_.push_back({ng + heuristic(m, q, to), ng, ns});
      std::push_heap(heap_.begin(), heap_.end(), later);
    }
  }
  return false;
}

bool Operators::reconnect(std::span<const Cell> path, int a, int b, Cell anchor, int radius,
                          MutationScope scope, const DangerArea& area, ScoreContext& sc, Rng& rng,
                          Path& segment) {
  const Lattice& lat = sc.lattice();
  const int n = static_cast<int>(path.size());
  assert(0 <= a && a < b && b < n);
  const Cell ca = path[a], cb = path[b];
  // The box around the anchor, grown to hold both ends, clipped to the lattice.
  const int x0 = std::max(0, std::min({anchor.x - radius, ca.x, cb.x}));
  const int y0 = std::max(0, std::min({anchor.y - radius, ca.y, cb.y}));
  const int x1 = std::min(lat.width() - 1, std::max({anchor.x + radius, ca.x, cb.x}));
  const int y1 = std::min(lat.height() - 1, std::max({anchor.y + radius, ca.y, cb.y}));
  if (!lat.inside(ca) || !lat.inside(cb)) return false;
  bx0_ = x0;
  by0_ = y0;
  bw_ = x1 - x0 + 1;
  bh_ = y1 - y0 + 1;
  const std::size_t cells = static_cast<std::size_t>(bw_) * bh_;
  enterable_.resize(cells);
  for (int y = y0; y <= y1; ++y) {
    std::uint8_t* row = enterable_.data() + static_cast<std::size_t>(y - y0) * bw_;
    for (int x = x0; x <= x1; ++x) {
      row[x - x0] = (scope == MutationScope::WholePath || area.contains(Cell{x, y})) ? 1 : 0;
    }
  }
  // Kept cells (index <= a or > b) may not be entered: the new part cannot loop with the rest.
  auto block = [&](Cell c) {
    if (c.x >= x0 && c.y >= y0 && c.x <= x1 && c.y <= y1) {
      enterable_[static_cast<std::size_t>(c.y - y0) * bw_ + (c.x - x0)] = 0;
    }
  };
  for (int i = 0; i <= a; ++i) block(path[i]);
  for (int i = b + 1; i < n; ++i) block(path[i]);

  const int in_dir = a >= 1 ? direction_of(path[a - 1], ca) : -1;
  const int out_dir = b + 1 < n ? direction_of(cb, path[b + 1]) : -1;
  segment.clear();
  bool found = false;
  if (rng.bernoulli(0.5)) {
    // Through a random free via cell of the box: a different route than the direct optimum.
    for (int attempt = 0; attempt < 4 && !found; ++attempt) {
      const Cell v{rng.uniform_int(x0, x1), rng.uniform_int(y0, y1)};
      if (v == ca || v == cb || !lat.free(v)) continue;
      if (!enterable_[static_cast<std::size_t>(v.y - y0) * bw_ + (v.x - x0)]) continue;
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

bool Operators::mutate(Antibody& ab, MutationScope scope, int radius, const DangerArea& area, ScoreContext& sc,
                       Rng& rng) {
  const Lattice& lat = sc.lattice();
  const Path& p = ab.path;
  const int n = static_cast<int>(p.size());
  if (n < 2) return false;
  const int r = std::max(1, radius);
  int j = -1;
  if (scope == MutationScope::DangerArea) {
    // Definition 4: anchor at a point of the antibody that is 1 (occupied) in the area; once
    // there is none, at any of its cells in the area, so a feasible antibody keeps improving.
    int count = 0;
    for (int k = 1; k < n; ++k) {
      if (lat.occupied(p[k]) && area.contains(p[k]) && rng.uniform_int(0, count++) == 0) j = k;
    }
    if (count == 0) {
      for (int k = 0; k < n; ++k) {
        if (area.contains(p[k]) && rng.uniform_int(0, count++) == 0) j = k;
      }
    }
    if (count == 0) return false;
  } else {
    j = rng.uniform_int(0, n - 1);
  }
  // Definition 4's index range [j-R, j+R].
  int a = std::max(0, j - rng.uniform_int(1, r));
  int b = std::min(n - 1, j + rng.uniform_int(1, r));
  if (scope == MutationScope::DangerArea) {
    // Only cells inside the danger area may be replaced: stop [a, b] at the first cell outside.
    for (int i = j - 1; i > a; --i) {
      if (!area.contains(p[i])) {
        a = i;
        break;
      }
    }
    for (int i = j + 1; i < b; ++i) {
      if (!area.contains(p[i])) {
        b = i;
        break;
      }
    }
  }
  if (b <= a) return false;
  if (!reconnect(p, a, b, p[j], r, scope, area, sc, rng, segment_)) return false;
  const int old_len = b - a + 1;
  if (static_cast<int>(segment_.size()) == old_len &&
      std::equal(segment_.begin(), segment_.end(), p.begin() + a)) {
    return false;
  }
  const ScoreContext::MoveScore before = sc.moves(p, a + 1, b + 1);
  spliced_.assign(p.begin(), p.begin() + a);
  spliced_.insert(spliced_.end(), segment_.begin(), segment_.end());
  spliced_.insert(spliced_.end(), p.begin() + b + 1, p.end());
  const int new_b = a + static_cast<int>(segment_.size()) - 1;
  const ScoreContext::MoveScore after = sc.moves(spliced_, a + 1, new_b + 1);
  ab.path.swap(spliced_);
  ab.f += after.f - before.f;
  ab.violations += after.violations - before.violations;
  ab.affinity = ab.f + sc.penalty() * ab.violations;
  return true;
}

bool Operators::crossover(Antibody& x, Antibody& y, MutationScope scope, const DangerArea& area,
                          ScoreContext& sc, Rng& rng) {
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
  for (int q = 1; q + 1 < ny; ++q) {
    const Cell c = y.path[q];
    if (!lat.inside(c)) continue;
    pos_stamp_[lat.index(c)] = pos_epoch_;
    pos_[lat.index(c)] = q;
  }
  int count = 0, cut_x = -1, cut_y = -1;
  for (int p = 1; p + 1 < nx; ++p) {
    const Cell c = x.path[p];
    if (!lat.inside(c) || pos_stamp_[lat.index(c)] != pos_epoch_) continue;
    if (scope == MutationScope::DangerArea && !area.contains(c)) continue;
    const int q = pos_[lat.index(c)];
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
