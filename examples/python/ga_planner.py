#!/usr/bin/env python3
"""A small genetic-algorithm path planner written in Python, run in dmiasim's loop beside DMIA-PP,
AIS-PP and A* on a paper scenario (identical obstacle motion, the same F and F*).

    PYTHONPATH=build/release/python python3 examples/python/ga_planner.py \
        scenarios/paper/fig7-crawler.yaml --seeds 1-3 --frame out/ga-frame.png

The GA ("ga", our own, not from the paper):
- an individual is a list of via-points (cells) between the start and the goal;
- it is decoded into a path by walking greedily from each point to the next (the free, allowed
  8-neighbour nearest to the target, never a cell already on the path), so most individuals are
  feasible paths; a walk that gets stuck ends the path short of the goal (infeasible);
- fitness is F of the decoded path, computed by dmiasim's own cost model (request.evaluate), plus
  a penalty of 1000 for an infeasible path, so the planner is scored exactly as the others are;
- the first population holds the straight walk and, at a replan, via-points taken from the memory
  cell (the previous path), then random ones; tournament selection, one-point crossover, and
  mutation that moves, inserts or deletes a via-point; the best two survive each generation;
- it stops after `generations` generations or `stall` generations without improvement and returns
  its best path: approximate when it is a valid path to the goal, else infeasible (never driven).
"""
import argparse
import random
import sys

import dmiasim

PENALTY = 1000.0
DIRS = [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)]


class GaPlanner:
    """A genetic algorithm over via-points; `solve(request)` is all dmiasim asks of a planner."""

    name = "ga"

    def __init__(self, population=20, generations=20, stall=6, max_via=4):
        self.population = population
        self.generations = generations
        self.stall = stall
        self.max_via = max_via
        self.rng = random.Random(1)

    def reset(self, seed):
        # Called before every run with the run's seed: the planner's own stream, like the built-in
        # planners' Rng(seed, "planner.<name>"); obstacle motion does not depend on it.
        self.rng = random.Random(f"ga-{seed}")

    # ---- decoding ---------------------------------------------------------------------------------
    def _prepare(self, request):
        occ = request.occupancy  # a copy, (height, width), row 0 = bottom
        self.w, self.h = request.width, request.height
        self.occ = occ.tolist()
        self.diag = request.cost.connectivity == 8
        self.start, self.goal = request.start, request.goal
        self.segments = {}

    def _free(self, x, y):
        return 0 <= x < self.w and 0 <= y < self.h and not self.occ[y][x]

    def _walk(self, a, b, visited):
        """Greedy 8-connected walk a -> b over free cells, no corner cuts, no revisits."""
        path = []
        x, y = a
        for _ in range(4 * (self.w + self.h)):
            if (x, y) == b:
                return path, True
            best, best_d = None, None
            for dx, dy in DIRS:
                if dx and dy and (not self.diag or not self._free(x + dx, y) or not self._free(x, y + dy)):
                    continue
                nx, ny = x + dx, y + dy
                if not self._free(nx, ny) or (nx, ny) in visited:
                    continue
                d = max(abs(b[0] - nx), abs(b[1] - ny)) + 0.01 * (abs(b[0] - nx) + abs(b[1] - ny))
                if best_d is None or d < best_d:
                    best, best_d = (nx, ny), d
            if best is None:
                return path, False
            x, y = best
            visited.add(best)
            path.append(best)
        return path, False

    def _decode(self, via):
        path = [self.start]
        visited = {self.start}
        for target in list(via) + [self.goal]:
            if not self._free(*target) and target != self.goal:
                continue
            seg, ok = self._walk(path[-1], target, visited)
            path.extend(seg)
            if not ok:
                return path, False
        return path, path[-1] == self.goal

    def _fitness(self, request, via):
        key = tuple(via)
        hit = self.segments.get(key)
        if hit is None:
            path, ok = self._decode(via)
            f = request.evaluate(path).total + (0.0 if ok else PENALTY)
            hit = self.segments[key] = (f, path, ok)
        return hit

    # ---- the GA -----------------------------------------------------------------------------------
    def _random_cell(self):
        return (self.rng.randrange(self.w), self.rng.randrange(self.h))

    def _mutate(self, via):
        via = list(via)
        r = self.rng.random()
        if via and r < 0.5:
            i = self.rng.randrange(len(via))
            x, y = via[i]
            via[i] = (min(self.w - 1, max(0, x + self.rng.randint(-3, 3))),
                      min(self.h - 1, max(0, y + self.rng.randint(-3, 3))))
        elif len(via) < self.max_via and r < 0.8:
            via.insert(self.rng.randrange(len(via) + 1), self._random_cell())
        elif via:
            del via[self.rng.randrange(len(via))]
        return via

    def solve(self, request):
        self._prepare(request)
        memory = request.memory
        pop = [[]]  # the straight greedy walk
        if len(memory) > 2:
            for _ in range(self.population // 3):
                k = self.rng.randint(1, self.max_via)
                idx = sorted(self.rng.sample(range(1, len(memory) - 1), min(k, len(memory) - 2)))
                pop.append([memory[i] for i in idx])
        while len(pop) < self.population:
            pop.append([self._random_cell() for _ in range(self.rng.randint(1, self.max_via))])

        best = min(pop, key=lambda v: self._fitness(request, v)[0])
        since = 0
        generations = 0
        for _ in range(self.generations):
            generations += 1
            scored = sorted(pop, key=lambda v: self._fitness(request, v)[0])
            nxt = scored[:2]  # elitism
            while len(nxt) < self.population:
                a = min(self.rng.sample(scored, 3), key=lambda v: self._fitness(request, v)[0])
                b = min(self.rng.sample(scored, 3), key=lambda v: self._fitness(request, v)[0])
                cut_a, cut_b = self.rng.randint(0, len(a)), self.rng.randint(0, len(b))
                child = (a[:cut_a] + b[cut_b:])[: self.max_via]
                if self.rng.random() < 0.7:
                    child = self._mutate(child)
                nxt.append(child)
            pop = nxt
            cand = min(pop, key=lambda v: self._fitness(request, v)[0])
            if self._fitness(request, cand)[0] < self._fitness(request, best)[0] - 1e-9:
                best, since = cand, 0
            else:
                since += 1
                if since >= self.stall:
                    break
        f, path, ok = self._fitness(request, best)
        status = "approximate" if ok and request.check(path) == "ok" else "infeasible"
        return dmiasim.PlanResult(path, status=status, generations=generations,
                                  evaluations=len(self.segments))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scenario")
    ap.add_argument("--seeds", default="1-3")
    ap.add_argument("--frame", help="write a PNG frame of the GA's run (seed: the first) here")
    ap.add_argument("--out", help="also write compare.json/.csv/.md into this folder")
    args = ap.parse_args(argv)

    ga = GaPlanner()
    result = dmiasim.compare(args.scenario, planners=["dmia", "ais", "astar", ga], seeds=args.seeds)
    print(result.table(), end="")
    if args.out:
        result.write(args.out, force=True)

    if args.frame:
        seed = dmiasim.parse_seeds(args.seeds)[0]
        spec = dmiasim.load_scenario_file(args.scenario, {"seed": seed})
        sim = dmiasim.Simulation(dmiasim.compile(spec), planner=ga)  # calls ga.reset(seed)
        summary = sim.run()
        if dmiasim.HAVE_RENDER:
            dmiasim.write_png(sim, args.frame)
            print(f"frame: {args.frame} (ga, seed {seed}: {summary['outcome']}, F = {summary['executed']['F']:.2f})")
        else:
            print("frame: not written, this dmiasim build has no renderer")
    return 0


if __name__ == "__main__":
    sys.exit(main())
