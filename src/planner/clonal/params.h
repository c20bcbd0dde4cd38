// The clonal planners' parameters (DMIA-PP, AIS-PP and the dmia-repair hybrid): the structs they
// run with, and the schemas of their scenario sections `planner.dmia` and `planner.ais` (keys,
// types, ranges, defaults, help), which their registry entries hand to the loader. Every default
// here is the documented default (scenarios/README.md, generated from these schemas).
#pragma once

#include <string>
#include <vector>

#include "core/params.h"

namespace dmiasim {

/// The mutation operator of Step 4, by name (`mutation:`).
enum class MutationOperator {
  /// The paper's danger mutation with no search in it: cut points a, b around a danger index j,
  /// a random free via cell, cut -> via -> cut joined by lattice line segments (Definition 4).
  Stochastic,
  /// The hybrid's operator: the cut points joined by a least-affinity local A* inside a box.
  Repair,
};
/// What a clonal planner does when no antibody is feasible at the end (`fallback:`).
enum class ClonalFallback {
  None,   ///< return the best antibody with status infeasible (the robot holds and asks again)
  Exact,  ///< the global exact search (counted: PlanResult::global_fallback)
};
/// Whether R grows during one event (`widen:`); the paper fixes R.
enum class RadiusWidening {
  None,         ///< R fixed (the paper; Fig. 6 runs with R fixed)
  Feasibility,  ///< double R (up to max_radius) while no antibody is feasible
  Quality,      ///< Feasibility, and also while a wider area still lowers F (the hybrid)
};

/// Where the stochastic danger mutation's new stretch may lie (`confine:`, planner.dmia only).
enum class DangerConfinement {
  /// Definition 4 confines where the mutation appears: the danger index j lies in the danger area
  /// and the cut points in [j - R, j + R]; the new stretch may leave the area (the default).
  Cut,
  /// The whole result stays in the area: every replaced and every new cell lies in it, so cells
  /// outside the area never change (the ablation: no detour wider than the area exists).
  Area,
};
/// How the stochastic mutation joins its cut points (`stretch:`).
enum class StretchRule {
  /// A randomised obstacle-avoiding walk through the via cell (walk.h): the lattice line where
  /// nothing is in the way, around an obstacle's boundary (hand drawn at random) where something
  /// is; it rejoins the old path at the first kept cell it meets (the default).
  Walk,
  /// Lattice lines cut -> via -> cut that may cross obstacles (the eq. 3 penalty then counts).
  Line,
};
/// The memory cell P_0^M of the first plan (`initial:`; Fig. 2: "we randomly set an
/// inappropriate path P_0^M for memory cell").
enum class InitialPath {
  Line,    ///< the straight lattice line from start to goal (it may cross obstacles)
  Random,  ///< obstacle-avoiding walks start -> a random free via cell -> goal
};
/// What the next event starts from after an event that found nothing feasible (`memory:`).
enum class MemoryRule {
  Keep,   ///< Step 5: the best antibody, feasible or not, is the next event's P^M (never driven)
  Reset,  ///< the ablation: the next event starts from P_0^M again
};

/// Parameters shared by the clonal planners (DMIA-PP, AIS-PP and the dmia-repair hybrid).
struct ClonalParams {
  int clones = 50;                     ///< N: clones of the memory cell (Step 3)
  int population = 50;                 ///< Q: population size of eq. 4 (Step 7)
  int selected = 10;                   ///< Step 6: how many of the best are kept
  double clonal_rate = 0.9;            ///< T_c: probability a selected antibody is cloned
  double mutation_rate = 0.2;          ///< T_m: probability a clone is mutated
  double crossover_rate = 0.2;         ///< probability of a crossover per pair
  int stall_generations = 10;          ///< g*: stop when the best is unchanged this many generations
  int max_generations = 300;           ///< generation cap
  double budget_ms = 0.0;              ///< wall-time budget per event; 0 = none
  double infeasible_penalty = 1000.0;  ///< added to F per occupied cell (eq. 3 affinity)
  MutationOperator mutation = MutationOperator::Stochastic;  ///< Step 4's operator
  ClonalFallback fallback = ClonalFallback::None;            ///< no feasible antibody: what then
  RadiusWidening widen = RadiusWidening::None;               ///< R fixed unless asked
  StretchRule stretch = StretchRule::Walk;                   ///< the stochastic mutation's new stretch
  InitialPath initial = InitialPath::Line;                   ///< P_0^M of the first plan
  MemoryRule memory = MemoryRule::Keep;                      ///< after an infeasible event
};

struct DmiaParams : ClonalParams {
  int danger_radius = 4;  ///< R in cells (Definition 3); AIS-PP uses the same R for its via cell
  int max_radius = 64;    ///< widening (if any) stops here
  /// dmia-repair only: its widening (feasibility and splices) stops here instead of max_radius.
  /// 0 = auto: the larger of max_radius and a quarter of the lattice's longer side (detours grow
  /// with the map; src/planner/clonal/README.md gives the measurements behind the quarter).
  int splice_radius = 0;
  DangerConfinement confine = DangerConfinement::Cut;  ///< where the danger mutation may act
};

struct AisParams : ClonalParams {};

/// One value's name as the scenario file spells it.
inline const char* to_name(MutationOperator m) { return m == MutationOperator::Repair ? "repair" : "stochastic"; }
inline const char* to_name(ClonalFallback f) { return f == ClonalFallback::Exact ? "exact" : "none"; }
inline const char* to_name(DangerConfinement c) { return c == DangerConfinement::Area ? "area" : "cut"; }
inline const char* to_name(StretchRule s) { return s == StretchRule::Line ? "line" : "walk"; }
inline const char* to_name(InitialPath i) { return i == InitialPath::Random ? "random" : "line"; }
inline const char* to_name(MemoryRule m) { return m == MemoryRule::Reset ? "reset" : "keep"; }
inline const char* to_name(RadiusWidening w) {
  return w == RadiusWidening::Quality ? "quality" : w == RadiusWidening::Feasibility ? "feasibility" : "none";
}

/// The names of the enums above as the scenario file spells them, in enum order.
const std::vector<std::string>& mutation_names();
const std::vector<std::string>& fallback_names();
const std::vector<std::string>& widen_names();
const std::vector<std::string>& stretch_names();
const std::vector<std::string>& initial_names();
const std::vector<std::string>& memory_names();
const std::vector<std::string>& confine_names();

/// The schema of `planner.dmia` (read by dmia, by the hybrid, and for R by ais) and of
/// `planner.ais`: the shared keys first, in the order the loader reads them.
SectionSchema dmia_schema();
SectionSchema ais_schema();

/// The parameters a section holds; keys it lacks (or a null section) keep the struct's defaults.
DmiaParams dmia_params(const ParamSection* section);
AisParams ais_params(const ParamSection* section);

/// The evaluations of one generation: P^M once and one per clone. Compare's equal-evaluations
/// budget never gives an event fewer (study/compare.h).
inline long evaluations_per_generation(const ClonalParams& c) {
  return static_cast<long>(c.clones < 1 ? 1 : c.clones) + 1;
}

}  // namespace dmiasim
