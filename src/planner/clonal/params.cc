#include "planner/clonal/params.h"

#include <algorithm>

#include "lattice/lattice.h"

namespace dmiasim {

namespace {

// Limits of the keys (scenarios/README.md "Planner parameters"): large enough for any lattice the
// loader accepts, small enough that no count or sum overflows.
constexpr long long kMaxPopulation = 100'000;
constexpr long long kMaxGenerations = 10'000'000;
constexpr long long kMaxRadius = kMaxLatticeCells;  ///< a radius in cells: no side is longer
constexpr double kMaxBudgetMs = 1e9;                ///< about 11.6 days
constexpr double kMaxPenalty = 1e30;                ///< the loader's bound of F over a run

ParamKey int_key(std::string name, long long def, long long lo, long long hi, std::string paper, std::string unit,
                 std::string help) {
  ParamKey k;
  k.name = std::move(name);
  k.type = ParamType::Int;
  k.default_value = def;
  k.int_lo = lo;
  k.int_hi = hi;
  k.paper = std::move(paper);
  k.unit = std::move(unit);
  k.help = std::move(help);
  return k;
}

ParamKey number_key(std::string name, double def, double lo, double hi, std::string paper, std::string unit,
                    std::string help) {
  ParamKey k;
  k.name = std::move(name);
  k.type = ParamType::Number;
  k.default_value = def;
  k.lo = lo;
  k.hi = hi;
  k.paper = std::move(paper);
  k.unit = std::move(unit);
  k.help = std::move(help);
  return k;
}

ParamKey name_key(std::string name, const std::vector<std::string>& names, std::size_t def, std::string noun,
                  std::string paper, std::string help) {
  ParamKey k;
  k.name = std::move(name);
  k.type = ParamType::Name;
  k.default_value = names.at(def);
  k.names = names;
  k.noun = std::move(noun);
  k.paper = std::move(paper);
  k.help = std::move(help);
  return k;
}

/// The sixteen keys both sections share, defaults from ClonalParams.
std::vector<ParamKey> clonal_keys() {
  const ClonalParams d;
  return {
      int_key("clones", d.clones, 1, kMaxPopulation, "N", "", "clones proliferated from the memory cell P^M (Step 3)"),
      int_key("population", d.population, 1, kMaxPopulation, "Q", "",
              "size of the cloned population P_g^C, shared out by affinity (Step 7, eq. 4)"),
      int_key("selected", d.selected, 1, kMaxPopulation, "R of Step 6", "",
              "the best antibodies kept by selection T_s (Step 6)"),
      number_key("clonal_rate", d.clonal_rate, 0.0, 1.0, "T_c", "", "probability that a selected antibody is cloned"),
      number_key("mutation_rate", d.mutation_rate, 0.0, 1.0, "T_m", "",
                 "probability that a clone is mutated (danger mutation for DMIA-PP, Step 4)"),
      number_key("crossover_rate", d.crossover_rate, 0.0, 1.0, "", "", "probability of a crossover per pair"),
      int_key("stall_generations", d.stall_generations, 1, kMaxGenerations, "g*", "",
              "stop when the best antibody is unchanged for this many generations (Step 5)"),
      int_key("max_generations", d.max_generations, 1, kMaxGenerations, "", "", "hard cap on generations"),
      number_key("budget_ms", d.budget_ms, 0.0, kMaxBudgetMs, "", "ms",
                 "wall-time budget per planning event; 0 = none"),
      number_key("infeasible_penalty", d.infeasible_penalty, 0.0, kMaxPenalty, "", "",
                 "added to F per occupied cell on a path (the affinity of eq. 3 for infeasible antibodies)"),
      name_key(
          "mutation", mutation_names(), static_cast<std::size_t>(d.mutation), "mutation operator", "T_m's operator",
          "Step 4's operator. `stochastic`: the paper's danger mutation, no search in it (cut points within R path "
          "indices of a danger index, a random free via cell within R, a new stretch between them by `stretch`). "
          "`repair`: the hybrid's least-affinity local A* between the cut points"),
      name_key("fallback", fallback_names(), static_cast<std::size_t>(d.fallback), "fallback", "",
               "no feasible antibody at the end of an event: `none` returns the best antibody with status "
               "`infeasible` (the robot holds its cell and asks again at the next step); `exact` runs the global "
               "exact search, counted as `global_fallback`"),
      name_key("widen", widen_names(), static_cast<std::size_t>(d.widen), "widening rule", "",
               "`none`: R fixed (the paper; Fig. 6 varies R across runs, not within one). `feasibility`: R doubles "
               "(up to `max_radius`) while no antibody is feasible. `quality`: that, and also while a wider area "
               "still lowers F by 1%"),
      name_key("stretch", stretch_names(), static_cast<std::size_t>(d.stretch), "stretch rule", "",
               "how `stochastic` joins its cut points through the via cell. `walk`: randomised obstacle-avoiding "
               "walks (the lattice line where nothing is in the way; around an obstacle's boundary, on a hand drawn "
               "at random, where something is; it rejoins the old path at the first kept cell it meets; a cut point "
               "inside an obstacle moves along the path to the nearest free cell). No search: one trajectory, no "
               "branching, no cost order; its moves are counted (`walk_steps`). `line`: lattice lines that may cross "
               "obstacles (the eq. 3 penalty counts)"),
      name_key("initial", initial_names(), static_cast<std::size_t>(d.initial), "initial path", "P_0^M",
               "the first plan's memory cell (Fig. 2: \"we randomly set an inappropriate path\"). `line`: the "
               "straight lattice line start -> goal (it crosses what is in the way). `random`: obstacle-avoiding "
               "walks start -> a random free via cell -> goal (the via drawn in the box around start and goal grown "
               "by half their distance, at least R)"),
      name_key("memory", memory_names(), static_cast<std::size_t>(d.memory), "memory rule", "P^M",
               "after an event that found nothing feasible. `keep` (Step 5: the best antibody \"will become a new "
               "memory cell\"): that antibody, never driven, is the next event's P^M (events.jsonl "
               "`infeasible_path`, drawn dashed orange in frames). `reset`: the ablation, the next event starts "
               "from P_0^M again"),
  };
}

void take_clonal(const ParamSection& s, ClonalParams& c) {
  c.clones = static_cast<int>(s.integer("clones"));
  c.population = static_cast<int>(s.integer("population"));
  c.selected = static_cast<int>(s.integer("selected"));
  c.clonal_rate = s.number("clonal_rate");
  c.mutation_rate = s.number("mutation_rate");
  c.crossover_rate = s.number("crossover_rate");
  c.stall_generations = static_cast<int>(s.integer("stall_generations"));
  c.max_generations = static_cast<int>(s.integer("max_generations"));
  c.budget_ms = s.number("budget_ms");
  c.infeasible_penalty = s.number("infeasible_penalty");
  c.mutation = static_cast<MutationOperator>(s.index("mutation", mutation_names()));
  c.fallback = static_cast<ClonalFallback>(s.index("fallback", fallback_names()));
  c.widen = static_cast<RadiusWidening>(s.index("widen", widen_names()));
  c.stretch = static_cast<StretchRule>(s.index("stretch", stretch_names()));
  c.initial = static_cast<InitialPath>(s.index("initial", initial_names()));
  c.memory = static_cast<MemoryRule>(s.index("memory", memory_names()));
}

}  // namespace

const std::vector<std::string>& mutation_names() {
  static const std::vector<std::string> n = {"stochastic", "repair"};
  return n;
}
const std::vector<std::string>& fallback_names() {
  static const std::vector<std::string> n = {"none", "exact"};
  return n;
}
const std::vector<std::string>& widen_names() {
  static const std::vector<std::string> n = {"none", "feasibility", "quality"};
  return n;
}
const std::vector<std::string>& stretch_names() {
  static const std::vector<std::string> n = {"walk", "line"};
  return n;
}
const std::vector<std::string>& initial_names() {
  static const std::vector<std::string> n = {"line", "random"};
  return n;
}
const std::vector<std::string>& memory_names() {
  static const std::vector<std::string> n = {"keep", "reset"};
  return n;
}
const std::vector<std::string>& confine_names() {
  static const std::vector<std::string> n = {"cut", "area"};
  return n;
}

SectionSchema dmia_schema() {
  const DmiaParams d;
  SectionSchema s;
  s.name = "dmia";
  s.help = "DMIA-PP's parameters (also read by `dmia-repair`, and for R and max_radius by `ais`)";
  s.keys = clonal_keys();
  s.keys.push_back(name_key(
      "confine", confine_names(), static_cast<std::size_t>(d.confine), "danger confinement", "Definition 4",
      "where the danger mutation (and crossover) may act. `cut`: Definition 4 confines where the mutation *appears* "
      "(\"the range [p_j - R, p_j + R]\"): the danger index j is an occupied cell in the danger area, the cut points "
      "lie in [j - R, j + R], and the new stretch may leave the area. `area`: the ablation, cells outside the danger "
      "area never change (no detour wider than the area can be made: the paper's own Fig. 2 and Fig. 6 results fail "
      "under it, see docs/reproductions.md)"));
  s.keys.push_back(int_key("danger_radius", d.danger_radius, 1, kMaxRadius, "R of Definition 3", "cells",
                           "half-size of the danger area around an occupied path point: cells with \\|x-x0\\| < R and "
                           "\\|y-y0\\| < R; also the index range [j-R, j+R] of Definition 4, and AIS-PP's R"));
  ParamKey max_radius =
      int_key("max_radius", d.max_radius, 1, kMaxRadius, "", "cells", "widening (if `widen` asks for it) stops here");
  max_radius.at_least = "danger_radius";
  s.keys.push_back(max_radius);
  ParamKey splice;
  splice.name = "splice_radius";
  splice.type = ParamType::IntOrAuto;
  splice.default_value = std::string("auto");
  splice.int_lo = 1;
  splice.int_hi = kMaxRadius;
  splice.at_least = "danger_radius";
  splice.unit = "cells";
  splice.help =
      "`dmia-repair` only (the others ignore it): where the hybrid's widening (feasibility and the splices) stops, "
      "in place of `max_radius`. `auto`: the larger of `max_radius` and a quarter of the lattice's longer side, "
      "rounded up (128 on a 512 x 512 lattice; 64 up to 256). Detours grow with the map; the measurements behind "
      "the quarter are in src/planner/clonal/README.md";
  s.keys.push_back(splice);
  // Messages list the keys as the section was first documented: the shared ones, then DMIA-PP's.
  s.listed = s.allowed_keys();
  const auto confine = s.listed.begin() + static_cast<std::ptrdiff_t>(clonal_keys().size());
  std::rotate(confine, confine + 1, s.listed.end());
  return s;
}

SectionSchema ais_schema() {
  SectionSchema s;
  s.name = "ais";
  s.help = "AIS-PP's parameters (its R and widening limit are `planner.dmia`'s `danger_radius` and `max_radius`)";
  s.keys = clonal_keys();
  return s;
}

namespace {

/// `section` over its schema's defaults: a section built in code may hold some keys only.
ParamSection complete(const SectionSchema& schema, const ParamSection& section) {
  ParamSection full = schema.defaults(section.loc);
  for (const auto& [key, value] : section.values) full.values[key] = value;
  return full;
}

}  // namespace

DmiaParams dmia_params(const ParamSection* given) {
  DmiaParams p;
  if (given == nullptr) return p;
  static const SectionSchema schema = dmia_schema();  // built once: it is asked per planning event
  const ParamSection s = complete(schema, *given);
  const ParamSection* section = &s;
  take_clonal(*section, p);
  p.danger_radius = static_cast<int>(section->integer("danger_radius"));
  p.max_radius = static_cast<int>(section->integer("max_radius"));
  p.splice_radius = static_cast<int>(section->integer("splice_radius", 0));  // auto: 0
  p.confine = static_cast<DangerConfinement>(section->index("confine", confine_names()));
  return p;
}

AisParams ais_params(const ParamSection* given) {
  AisParams p;
  static const SectionSchema schema = ais_schema();
  if (given != nullptr) take_clonal(complete(schema, *given), p);
  return p;
}

}  // namespace dmiasim
