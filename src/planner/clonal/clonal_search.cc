#include "planner/clonal/clonal_search.h"

#include <algorithm>
#include <cassert>
#include <cstdlib>
#include <numeric>

#include "lattice/lattice.h"
#include "planner/astar/astar.h"

namespace dmiasim {

const char* to_name(ClonalStop s) {
  switch (s) {
    case ClonalStop::None: return "none";
    case ClonalStop::Stall: return "stall";
    case ClonalStop::GenerationCap: return "generation_cap";
    case ClonalStop::IterationCap: return "iteration_cap";
    case ClonalStop::EvaluationCap: return "evaluation_cap";
    case ClonalStop::Budget: return "budget";
    case ClonalStop::Signal: return "signal";
    case ClonalStop::Idle: return "idle";
  }
  return "none";
}

bool ClonalSearch::mutate_clone(Antibody& ab, MutationOperator op, MutationScope scope, int radius,
                                const DangerArea& area, ScoreContext& sc, Rng& rng) {
  // A few tries: a draw can pick a segment that reconnects to exactly what was there (or, for the
  // stochastic operator, a via cell that is not free or a line that leaves the area).
  for (int attempt = 0; attempt < kMutationTries; ++attempt) {
    const bool changed = op == MutationOperator::Stochastic ? ops_.mutate_stochastic(ab, scope, radius, area, sc, rng, rule_)
                                                            : ops_.mutate_repair(ab, scope, radius, area, sc, rng);
    if (changed) return true;
  }
  return false;
}

ClonalSearch::Outcome ClonalSearch::run(const Antibody& memory, const ClonalParams& params, MutationScope scope,
                                        int radius, const DangerArea& area, ScoreContext& sc, Rng& rng,
                                        ClonalLimits& limits, std::vector<double>& best_per_generation,
                                        int infeasible_stall) {
  const int n_clones = std::max(1, params.clones);
  const int q_total = std::max(1, params.population);
  const int n_selected = std::max(1, params.selected);
  ops_.begin_run();
  Outcome out;
  out.best = memory;
  parents_.resize(1);
  parents_[0] = memory;
  counts_.assign(1, n_clones);  // Step 3: N clones of the memory cell
  int stall = 0, idle = 0;
  for (;;) {
    // Steps 3/7 + 4: clone each parent counts_[i] times and mutate each clone with probability
    // T_m. A clone left unmutated (or that reconnects unchanged) is a copy of its parent, which
    // is in the pool already: Step 4 would delete it as "the same one", so it is never built.
    // If the draw mutates none, one clone of the best is mutated, so every generation explores.
    // Every mutated clone is one affinity evaluation: the evaluation cap is checked before each.
    std::size_t n_active = 0;
    const bool per_point = rule_.per_danger_point && params.mutation == MutationOperator::Stochastic &&
                           scope != MutationScope::WholePath;
    auto spawn = [&](const Antibody& parent) {
      if (n_active == clones_.size()) clones_.emplace_back();
      Antibody& c = clones_[n_active];
      c = parent;
      if (!mutate_clone(c, params.mutation, scope, radius, area, sc, rng)) return;
      ++n_active;
      // One danger mutation per danger point the clone still has (each one evaluation, within
      // the cap): at most as many more as it had violations, stopping once it is feasible.
      for (int more = c.violations; per_point && more > 0 && !c.feasible() && limits.can_evaluate(1); --more) {
        if (!mutate_clone(c, params.mutation, scope, radius, area, sc, rng)) break;
      }
    };
    for (std::size_t i = 0; i < parents_.size() && limits.can_evaluate(1); ++i) {
      for (int k = 0; k < counts_[i] && limits.can_evaluate(1); ++k) {
        if (rng.bernoulli(params.mutation_rate)) spawn(parents_[i]);
      }
    }
    if (n_active == 0 && limits.can_evaluate(1)) spawn(parents_[0]);
    if (n_active == 0 && !limits.can_evaluate(1)) {  // the evaluation cap: no generation left
      out.stop = ClonalStop::EvaluationCap;
      break;
    }
    // No clone changed (every draw was rejected or reproduced its parent) for kIdleGenerations
    // generations in a row: the population can no longer change, so waiting for g* or a budget
    // could only spin.
    idle = n_active == 0 ? idle + 1 : 0;
    if (idle >= kIdleGenerations) {
      out.stop = ClonalStop::Idle;
      break;
    }
    // Crossover of consecutive pairs with probability T_x (two evaluations: both children).
    for (std::size_t i = 0; i + 1 < n_active; i += 2) {
      if (limits.can_evaluate(2) && rng.bernoulli(params.crossover_rate)) {
        ops_.crossover(clones_[i], clones_[i + 1], scope, area, sc, rng, rule_.confine_to_area);
      }
    }
    for (std::size_t i = 0; i < n_active; ++i) clones_[i].hash = path_hash(clones_[i].path);
    ++out.generations;
    ++limits.generations_done;

    // Rank the mutated clones together with the last selected ones (elitist: the best never
    // gets lost, so "unchanged for g* generations" is well defined), lowest affinity first.
    const int n_c = static_cast<int>(n_active), n_all = n_c + static_cast<int>(parents_.size());
    auto at = [&](int i) -> const Antibody& {
      return i < n_c ? clones_[static_cast<std::size_t>(i)] : parents_[static_cast<std::size_t>(i - n_c)];
    };
    order_.resize(static_cast<std::size_t>(n_all));
    std::iota(order_.begin(), order_.end(), 0);
    std::sort(order_.begin(), order_.end(), [&](int u, int v) {
      const Antibody &x = at(u), &y = at(v);
      if (x.affinity != y.affinity) return x.affinity < y.affinity;
      if (x.hash != y.hash) return x.hash < y.hash;
      return u < v;
    });
    int unique = 0;
    for (int k = 0; k < n_all; ++k) {
      const Antibody& x = at(order_[static_cast<std::size_t>(k)]);
      if (unique > 0) {
        const Antibody& prev = at(order_[static_cast<std::size_t>(unique - 1)]);
        if (prev.hash == x.hash && prev.path == x.path) continue;  // Step 4: delete the same one
      }
      order_[static_cast<std::size_t>(unique++)] = order_[static_cast<std::size_t>(k)];
    }
    const Antibody& gen_best = at(order_[0]);
    if (gen_best.affinity < out.best.affinity - 1e-9) {
      out.best = gen_best;
      stall = 0;
    } else {
      ++stall;
    }
    best_per_generation.push_back(out.best.affinity);
    if (limits.first_feasible_generation < 0 && out.best.feasible()) {
      limits.first_feasible_generation = limits.generations_done;
    }

    // Step 5: the best unchanged for g* generations, or a cap or the time budget. While nothing
    // feasible has been found, a shorter stall ends the run: solve_clonal() then widens R.
    const int g_star = std::max(1, params.stall_generations);
    const int stall_limit = (out.best.feasible() || infeasible_stall <= 0) ? g_star : std::min(g_star, infeasible_stall);
    if (stall >= stall_limit) {
      out.stop = ClonalStop::Stall;
      break;
    }
    if (out.generations >= params.max_generations) {
      out.stop = ClonalStop::GenerationCap;
      break;
    }
    if (limits.exhausted()) {
      out.stop = limits.stop_reason();
      break;
    }

    // Step 6: keep the `selected` best.
    const int n_keep = std::min(n_selected, unique);
    next_parents_.resize(static_cast<std::size_t>(n_keep));
    for (int k = 0; k < n_keep; ++k) next_parents_[static_cast<std::size_t>(k)] = at(order_[static_cast<std::size_t>(k)]);
    parents_.swap(next_parents_);

    // Step 7: each selected antibody proliferates with probability T_c; those that do share the Q
    // clones by eq. 4 with fitness_i = 1 / (1 + A_i - A_min), which is 1 for the best and falls as
    // the affinity A (our F plus penalties, lower is better) grows. At least the best proliferates.
    const double a_min = parents_[0].affinity;
    fitness_.assign(parents_.size(), 0.0);
    bool any = false;
    for (std::size_t i = 0; i < parents_.size(); ++i) {
      if (rng.bernoulli(params.clonal_rate)) {
        fitness_[i] = 1.0 / (1.0 + parents_[i].affinity - a_min);
        any = true;
      }
    }
    if (!any) fitness_[0] = 1.0;
    clone_counts(fitness_, q_total, counts_);
  }
  return out;
}

Path initial_memory(const PlanRequest& request, std::vector<int>& loop_scratch) {
  const Lattice& lat = *request.lattice;
  const Connectivity conn = request.cost->connectivity;
  const Cell start = request.start, goal = request.goal;
  const Path* mem = request.memory;
  if (mem == nullptr || mem->empty()) return straight_line(start, goal, conn);  // Fig. 2
  Path out;
  if (mem->front() == start) {
    out = *mem;
  } else {
    std::size_t nearest = 0;
    int best = -1;
    for (std::size_t i = 0; i < mem->size(); ++i) {
      const Cell c = (*mem)[i];
      const int d = std::max(std::abs(c.x - start.x), std::abs(c.y - start.y));
      if (best < 0 || d <= best) {
        best = d;
        nearest = i;
      }
    }
    out = straight_line(start, (*mem)[nearest], conn);
    out.insert(out.end(), mem->begin() + static_cast<std::ptrdiff_t>(nearest) + 1, mem->end());
  }
  const auto at_goal = std::find(out.begin(), out.end(), goal);
  if (at_goal != out.end()) {
    out.erase(at_goal + 1, out.end());
  } else {
    const Path tail = straight_line(out.back(), goal, conn);
    out.insert(out.end(), tail.begin() + 1, tail.end());
  }
  remove_loops(out, lat.width(), lat.height(), loop_scratch);
  return out;
}

Path random_initial_path(const Lattice& lat, const CostModel& cost, Cell start, Cell goal, int margin, Rng& rng,
                         ObstacleWalk& walker, std::vector<int>& loop_scratch) {
  const int half = std::max(std::abs(goal.x - start.x), std::abs(goal.y - start.y)) / 2;
  const int grow = std::max(margin, half);
  const int x0 = std::max(0, std::min(start.x, goal.x) - grow), x1 = std::min(lat.width() - 1, std::max(start.x, goal.x) + grow);
  const int y0 = std::max(0, std::min(start.y, goal.y) - grow), y1 = std::min(lat.height() - 1, std::max(start.y, goal.y) + grow);
  const long cap = ObstacleWalk::default_cap(lat);
  Path out;
  for (int attempt = 0; attempt < 8; ++attempt) {
    const Cell via{rng.uniform_int(x0, x1), rng.uniform_int(y0, y1)};
    if (!lat.free(via) && via != start) continue;
    out.assign(1, start);
    if (!walker.walk(lat, cost, start, via, rng, cap, out)) continue;
    if (!walker.walk(lat, cost, via, goal, rng, cap, out)) continue;
    remove_loops(out, lat.width(), lat.height(), loop_scratch);
    return out;
  }
  out.assign(1, start);
  if (walker.walk(lat, cost, start, goal, rng, cap, out)) {
    remove_loops(out, lat.width(), lat.height(), loop_scratch);
    return out;
  }
  return straight_line(start, goal, cost.connectivity);
}

bool reachable(const Lattice& lat, const CostModel& cost, Cell start, Cell goal, ClonalWorkspace& ws) {
  const std::size_t cells = static_cast<std::size_t>(lat.size());
  if (ws.seen_stamp.size() != cells) {
    ws.seen_stamp.assign(cells, 0);
    ws.seen_epoch = 0;
  }
  if (++ws.seen_epoch == 0) {
    std::fill(ws.seen_stamp.begin(), ws.seen_stamp.end(), 0);
    ws.seen_epoch = 1;
  }
  if (start == goal) return true;
  // move_allowed() over lattice indices: the neighbour inside and free, and for a diagonal both
  // orthogonal neighbours free (no corner cut); the goal is recognised when it is first reached.
  const int w = lat.width(), h = lat.height();
  const int goal_i = lat.index(goal);
  const int step = cost.connectivity == Connectivity::Eight ? 1 : 2;
  std::uint32_t* const seen = ws.seen_stamp.data();
  const std::uint32_t epoch = ws.seen_epoch;
  ws.queue.clear();
  ws.queue.push_back(lat.index(start));
  seen[static_cast<std::size_t>(lat.index(start))] = epoch;
  for (std::size_t head = 0; head < ws.queue.size(); ++head) {
    const int i = ws.queue[head];
    const int x = i % w, y = i / w;
    for (int d = 0; d < 8; d += step) {
      const int qx = x + kDirX[d], qy = y + kDirY[d];
      if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
      const int qi = qy * w + qx;
      if (lat.occupied(qi)) continue;
      if ((d & 1) && (lat.occupied(y * w + qx) || lat.occupied(qy * w + x))) continue;  // corner cut
      if (seen[static_cast<std::size_t>(qi)] == epoch) continue;
      if (qi == goal_i) return true;
      seen[static_cast<std::size_t>(qi)] = epoch;
      ws.queue.push_back(qi);
    }
  }
  return false;
}

PlanResult solve_clonal(const PlanRequest& request, const ClonalParams& params, const ClonalMode& mode,
                        Rng& rng, ClonalWorkspace& ws) {
  assert(request.lattice && request.cost);
  const Lattice& lat = *request.lattice;
  const CostModel& m = *request.cost;
  const Stopwatch clock;
  PlanResult result;
  const Cell start = request.start, goal = request.goal;
  if (auto trivial = answer_trivial_request(request)) return *std::move(trivial);  // bad ends, start == goal

  ws.score.reset(lat, m, params.infeasible_penalty);
  ws.search.set_rule(mode.stochastic);
  const long searches_before = ws.search.searches_run();
  const long walk_before = ws.search.walk_steps();
  ClonalLimits limits;
  auto finish = [&](PlanStatus status, Path path) {
    result.status = status;
    result.iterations = result.generations;
    result.evaluations = ws.score.evaluations();
    result.local_searches = ws.search.searches_run() - searches_before;
    result.walk_steps = ws.search.walk_steps() - walk_before;
    result.first_feasible_generation = static_cast<int>(limits.first_feasible_generation);
    result.path = std::move(path);
    if (!result.path.empty()) result.cost = evaluate(m, lat, result.path);
  };
  // The `memory: reset` ablation forgets an infeasible memory cell: the event starts from P_0^M.
  const bool forget = request.memory_infeasible && params.memory == MemoryRule::Reset;
  const bool first_plan = request.memory == nullptr || request.memory->empty() || forget;
  if (first_plan && mode.exact_first_plan) {
    // The hybrid seeds its memory cell with the exact optimum: a path nothing can improve, so no
    // generation runs. Counted as an exact search (not a fallback: nothing failed).
    PlanResult exact = plan_exact(lat, m, start, goal);
    result.exact_searches = 1;
    finish(exact.status, has_path(exact.status) ? std::move(exact.path) : Path{});
    return result;
  }
  Antibody memory;
  const int base_radius = std::max(1, request.danger.radius > 0 ? request.danger.radius : mode.radius);
  if (first_plan && params.initial == InitialPath::Random) {
    memory.path = random_initial_path(lat, m, start, goal, base_radius, rng, ws.search.walker(), ws.loops);
  } else if (forget) {
    memory.path = straight_line(start, goal, m.connectivity);
  } else {
    memory.path = initial_memory(request, ws.loops);
  }
  ws.score.score(memory);  // Step 1: P^M is the first antibody scored (one evaluation)
  if (memory.feasible()) limits.first_feasible_generation = 0;
  const double memory_f = memory.f;  // the memory cell's F terms, before any repair

  // Step 0 / Definition 2: the danger points are the signalled ones plus every cell of the memory
  // cell that is occupied (or entered by an illegal move).
  std::vector<Cell> points;
  for (const Cell c : request.danger.points) {
    if (lat.inside(c)) points.push_back(c);
  }
  auto add_violations = [&](const Path& p) {
    for (int k = 1; k < static_cast<int>(p.size()); ++k) {
      if (ws.score.move(p, k).violations > 0) points.push_back(p[static_cast<std::size_t>(k)]);
    }
  };
  add_violations(memory.path);
  if (first_plan && mode.whole_initial_line_in_danger) {
    points.insert(points.end(), memory.path.begin() + 1, memory.path.end());
  }
  int radius = base_radius;
  result.radius_used = radius;

  // Step 2: no danger signal, nothing to do.
  if (mode.idle_without_danger && points.empty() && memory.feasible()) {
    finish(PlanStatus::Approximate, memory.path);
    return result;
  }

  limits.clock = &clock;
  limits.score = &ws.score;
  limits.termination = &request.termination;
  limits.budget_ms = request.termination.budget_ms;
  if (params.budget_ms > 0.0) limits.budget_ms = std::min(limits.budget_ms, params.budget_ms);
  limits.max_generations = request.termination.max_iterations;
  limits.max_evaluations = request.termination.max_evaluations;

  // R is fixed unless the scenario asks for widening (the paper fixes R; Fig. 6 varies it across
  // runs, never within one). With feasibility widening a run that finds nothing feasible ends
  // sooner (mode.infeasible_stall), so R doubles soon; without it the run keeps g*.
  const bool widen_for_feasibility = mode.widen != RadiusWidening::None;
  const int infeasible_stall = widen_for_feasibility ? mode.infeasible_stall : 0;
  bool found = false, checked_reachable = false;
  Antibody best = memory;
  // The hybrid's seed: the best detour through the whole area, found by one direct local search.
  auto seed = [&](Antibody& from, int r) {
    if (!mode.seed_area_splice || mode.scope != MutationScope::DangerArea || !limits.can_evaluate(1)) return;
    Antibody s = from;
    if (ws.search.splice_area(s, r, ws.area, ws.score, rng) && s.affinity < from.affinity - 1e-9) from = std::move(s);
  };
  // The first plan with the cut confined: the whole antibody is in danger (see ClonalMode).
  const MutationScope scope = first_plan && mode.whole_initial_line_in_danger && mode.scope == MutationScope::DangerArea &&
                                      params.mutation == MutationOperator::Stochastic &&
                                      !mode.stochastic.confine_to_area
                                  ? MutationScope::WholeAntibody
                                  : mode.scope;
  for (;;) {
    if (scope == MutationScope::DangerArea) ws.area.build(lat, points, radius);
    seed(memory, radius);
    ClonalSearch::Outcome run = ws.search.run(memory, params, scope, radius, ws.area, ws.score, rng, limits,
                                              result.best_f_per_generation, infeasible_stall);
    result.generations += run.generations;
    result.radius_used = radius;
    result.stop = to_name(run.stop);
    best = std::move(run.best);
    if (best.feasible()) {
      found = true;
      break;
    }
    if (!checked_reachable) {
      // Not a fallback: a BFS that answers only whether any feasible path exists (it returns
      // none), so an unreachable goal is NoPath, as the exact planner says, not "infeasible".
      checked_reachable = true;
      ++result.reachability_checks;  // one flood fill of the lattice: work, counted
      if (!reachable(lat, m, start, goal, ws)) {
        finish(PlanStatus::NoPath, {});
        return result;
      }
    }
    if (!widen_for_feasibility || radius >= mode.max_radius || limits.exhausted()) break;
    // Feasibility widening (asked for): double R and go on from the best so far.
    radius = std::min(2 * radius, std::max(radius, mode.max_radius));
    memory = best;
    add_violations(memory.path);
  }

  // Quality widening (asked for: the hybrid's default): the detour that is best inside the area
  // of radius R may still be far from the best path (the optimum can leave the area). Go on from
  // the converged best at 2R, 4R, ... while a round lowers F by widen_gain, within max_radius and
  // the budget. Skipped when the repair of a memory cell costs little over its own F: if that was
  // optimal before the change (new obstacles only raise F*), a wider area cannot gain more than
  // this difference. The first plan's straight line was never a good path (its F even counts
  // cells inside obstacles), so there the bound does not apply.
  auto worth_widening = [&] {
    return first_plan || mode.widen_by_splices || best.f - memory_f > mode.widen_gain * best.f;
  };
  while (found && mode.widen == RadiusWidening::Quality && radius < mode.max_radius && !limits.exhausted() &&
         worth_widening()) {
    const int wider = std::min(2 * radius, mode.max_radius);
    if (scope == MutationScope::DangerArea) ws.area.build(lat, points, wider);
    Antibody start_round = best;
    seed(start_round, wider);
    if (mode.widen_by_splices) {
      // The hybrid: a wider area is tried by its one direct splice, not by a clonal run.
      radius = wider;
      result.radius_used = wider;
      if (start_round.feasible() && start_round.affinity < best.affinity - 1e-9) best = std::move(start_round);
      continue;
    }
    ClonalParams round = params;
    if (mode.widen_stall > 0) round.stall_generations = std::min(params.stall_generations, mode.widen_stall);
    ClonalSearch::Outcome run = ws.search.run(start_round, round, scope, wider, ws.area, ws.score, rng, limits,
                                              result.best_f_per_generation, infeasible_stall);
    result.generations += run.generations;
    result.stop = to_name(run.stop);
    radius = wider;
    result.radius_used = wider;
    if (!(run.best.feasible() && run.best.affinity < best.affinity - 1e-9)) break;
    const bool paid = run.best.affinity < best.affinity - mode.widen_gain * best.affinity;
    best = std::move(run.best);
    if (!paid) break;
  }

  // SIGINT/SIGTERM: stop at once (no exact search), nothing to drive.
  if (limits.interrupted) {
    finish(PlanStatus::Timeout, std::move(best.path));
    return result;
  }
  if (found) {
    finish(PlanStatus::Approximate, std::move(best.path));
    return result;
  }
  if (mode.fallback == ClonalFallback::Exact) {
    // The scenario asked for it: the global exact search (past the budget if need be), counted.
    PlanResult exact = plan_exact(lat, m, start, goal);
    result.exact_searches = 1;
    if (!has_path(exact.status)) {
      finish(exact.status, {});
      return result;
    }
    result.global_fallback = true;
    finish(PlanStatus::Approximate, std::move(exact.path));
    return result;
  }
  // No feasible antibody and no fallback: the best antibody, shown but never driven.
  result.violations = best.violations;
  finish(PlanStatus::Infeasible, std::move(best.path));
  return result;
}

}  // namespace dmiasim
