// The schemas of planner.dmia and planner.ais (planner/clonal/params.*): their defaults are the
// structs' defaults, every key reaches its field, and the order of the keys is the loader's.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "planner/clonal/params.h"

namespace dmiasim {
namespace {

TEST(ClonalParams, TheSchemaDefaultsAreTheStructDefaults) {
  const DmiaParams d;
  const ParamSection s = dmia_schema().defaults();
  const DmiaParams from = dmia_params(&s);
  EXPECT_EQ(from.clones, d.clones);
  EXPECT_EQ(from.population, d.population);
  EXPECT_EQ(from.selected, d.selected);
  EXPECT_EQ(from.clonal_rate, d.clonal_rate);
  EXPECT_EQ(from.mutation_rate, d.mutation_rate);
  EXPECT_EQ(from.crossover_rate, d.crossover_rate);
  EXPECT_EQ(from.stall_generations, d.stall_generations);
  EXPECT_EQ(from.max_generations, d.max_generations);
  EXPECT_EQ(from.budget_ms, d.budget_ms);
  EXPECT_EQ(from.infeasible_penalty, d.infeasible_penalty);
  EXPECT_EQ(from.danger_radius, 4);
  EXPECT_EQ(from.max_radius, 64);
  EXPECT_EQ(from.splice_radius, 0);  // auto
  EXPECT_EQ(std::get<std::string>(s.values.at("splice_radius")), "auto");
  EXPECT_EQ(from.confine, DangerConfinement::Cut);
  EXPECT_EQ(from.mutation, MutationOperator::Stochastic);
  EXPECT_EQ(from.memory, MemoryRule::Keep);
  // No section at all: the defaults too.
  EXPECT_EQ(dmia_params(nullptr).danger_radius, 4);
  EXPECT_EQ(ais_params(nullptr).clones, 50);
}

TEST(ClonalParams, EveryKeyReachesItsField) {
  ParamSection s;  // as code writes one: some keys only, the rest default
  s.set("clones", 7);
  s.set("clonal_rate", 0.5);
  s.set("widen", "quality");
  s.set("stretch", "line");
  s.set("initial", "random");
  s.set("fallback", "exact");
  s.set("confine", "area");
  s.set("splice_radius", 90);
  s.set("danger_radius", 3);
  const DmiaParams p = dmia_params(&s);
  EXPECT_EQ(p.clones, 7);
  EXPECT_EQ(p.population, 50);
  EXPECT_EQ(p.clonal_rate, 0.5);
  EXPECT_EQ(p.widen, RadiusWidening::Quality);
  EXPECT_EQ(p.stretch, StretchRule::Line);
  EXPECT_EQ(p.initial, InitialPath::Random);
  EXPECT_EQ(p.fallback, ClonalFallback::Exact);
  EXPECT_EQ(p.confine, DangerConfinement::Area);
  EXPECT_EQ(p.splice_radius, 90);
  EXPECT_EQ(p.danger_radius, 3);
  ParamSection a;
  a.set("mutation", "repair");
  a.set("memory", "reset");
  a.set("budget_ms", 12.5);
  const AisParams q = ais_params(&a);
  EXPECT_EQ(q.mutation, MutationOperator::Repair);
  EXPECT_EQ(q.memory, MemoryRule::Reset);
  EXPECT_EQ(q.budget_ms, 12.5);
  EXPECT_EQ(evaluations_per_generation(q), 51);
}

TEST(ClonalParams, KeysAreReadInTheOrderOfTheirChecksAndListedAsDocumented) {
  const SectionSchema d = dmia_schema(), a = ais_schema();
  ASSERT_EQ(a.keys.size(), 16u);
  ASSERT_EQ(d.keys.size(), 20u);
  for (std::size_t i = 0; i < a.keys.size(); ++i) EXPECT_EQ(d.keys[i].name, a.keys[i].name);
  // confine is read before the radii (a file with two errors reports confine's first) ...
  EXPECT_EQ(d.keys[16].name, "confine");
  EXPECT_EQ(d.keys[17].name, "danger_radius");
  EXPECT_EQ(d.keys[18].name, "max_radius");
  EXPECT_EQ(d.keys[18].at_least, "danger_radius");
  EXPECT_EQ(d.keys[19].name, "splice_radius");
  EXPECT_EQ(d.keys[19].at_least, "danger_radius");
  // ... but messages list it last, as "allowed keys: ..." always did.
  const std::vector<std::string> listed = d.allowed_keys();
  EXPECT_EQ(listed.back(), "confine");
  EXPECT_EQ(listed[16], "danger_radius");
  for (const ParamKey& k : d.keys) EXPECT_FALSE(k.help.empty()) << k.name;
}

}  // namespace
}  // namespace dmiasim
