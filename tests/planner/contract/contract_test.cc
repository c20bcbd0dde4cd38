// The planner contract, checked alike for every name in planner_names() (OMPL tests every
// planner on the same problems): bad ends, start == goal, a walled-off goal, a path on a map with
// a gap, determinism under one seed, and an interrupt. A planner registered at run time (here an
// A* behind the registry's checking adapter) is one of the names, so it is held to the same rules.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "core/interrupt.h"
#include "lattice/lattice.h"
#include "model/model.h"
#include "planner/astar/astar.h"
#include "planner/factory.h"
#include "scenario/loader.h"

namespace dmiasim {
namespace {

const char* kRoom = R"(
name: contract-room
lattice: {width: 12, height: 8}
robot: {start: [0, 0], goal: [11, 7]}
planner: {algorithm: astar}
)";

/// Every planner name, after registering one planner the way a plugin does.
std::vector<std::string> contract_names() {
  if (!is_registered_planner("contract-plugin")) {
    register_planner("contract-plugin", [](const PlannerSpec&, std::uint64_t) -> std::unique_ptr<Planner> {
      return std::make_unique<AStarPlanner>();
    });
  }
  return planner_names();
}

class PlannerContract : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model_ = std::make_unique<Model>(compile(load_scenario_text(kRoom, "contract.yaml", ".")));
    lat_ = Lattice(model_->width, model_->height, model_->cell_m);
  }
  std::unique_ptr<Planner> make(std::uint64_t seed = 1) const {
    auto p = make_planner(GetParam(), model_->spec.planner, seed);
    EXPECT_NE(p, nullptr) << GetParam();
    return p;
  }
  PlanRequest request(Cell start, Cell goal) const {
    PlanRequest r;
    r.lattice = &lat_;
    r.cost = &model_->spec.cost;
    r.start = start;
    r.goal = goal;
    r.danger.radius = 4;
    r.termination = planner_termination(GetParam(), model_->spec.planner);  // the caps the loop would set
    return r;
  }
  /// A wall at x = 6, open at `gap_y` (or closed when gap_y < 0).
  void wall(int gap_y) {
    for (int y = 0; y < lat_.height(); ++y) {
      if (y != gap_y) lat_.set_static({6, y}, true);
    }
  }

  std::unique_ptr<Model> model_;
  Lattice lat_{1, 1, 1.0};
};

TEST_P(PlannerContract, AStartOutsideTheLatticeIsInvalidStart) {
  const PlanResult r = make()->solve(request({-1, 0}, {11, 7}));
  EXPECT_EQ(r.status, PlanStatus::InvalidStart);
  EXPECT_TRUE(r.path.empty());
}

TEST_P(PlannerContract, AGoalOutsideOrOccupiedIsInvalidGoal) {
  EXPECT_EQ(make()->solve(request({0, 0}, {12, 7})).status, PlanStatus::InvalidGoal);
  lat_.set_static({11, 7}, true);
  const PlanResult r = make()->solve(request({0, 0}, {11, 7}));
  EXPECT_EQ(r.status, PlanStatus::InvalidGoal);
  EXPECT_TRUE(r.path.empty());
}

TEST_P(PlannerContract, StartOnTheGoalIsTheOneCellPath) {
  const PlanResult r = make()->solve(request({3, 4}, {3, 4}));
  EXPECT_EQ(r.status, PlanStatus::Exact);
  EXPECT_EQ(r.path, (Path{{3, 4}}));
  EXPECT_DOUBLE_EQ(r.cost.total, evaluate(model_->spec.cost, lat_, r.path).total);
}

TEST_P(PlannerContract, AWalledOffGoalGetsNoDrivablePath) {
  wall(-1);
  const PlanResult r = make()->solve(request({0, 0}, {11, 7}));
  EXPECT_FALSE(has_path(r.status)) << to_string(r.status);
  EXPECT_TRUE(r.status == PlanStatus::NoPath || r.status == PlanStatus::Infeasible || r.status == PlanStatus::Timeout)
      << to_string(r.status);
}

TEST_P(PlannerContract, APathThroughTheGapIsValidAndScoredByTheCostModel) {
  wall(5);
  const PlanResult r = make()->solve(request({0, 0}, {11, 7}));
  ASSERT_TRUE(has_path(r.status)) << to_string(r.status);
  ASSERT_FALSE(r.path.empty());
  EXPECT_EQ(r.path.front(), (Cell{0, 0}));
  EXPECT_EQ(r.path.back(), (Cell{11, 7}));
  EXPECT_EQ(check_path(model_->spec.cost, lat_, r.path), PathCheck::Ok);
  EXPECT_DOUBLE_EQ(r.cost.total, evaluate(model_->spec.cost, lat_, r.path).total);
  const Path optimum = plan_exact(lat_, model_->spec.cost, {0, 0}, {11, 7}).path;
  EXPECT_GE(r.cost.total, evaluate(model_->spec.cost, lat_, optimum).total - 1e-9);  // nothing beats the optimum
}

TEST_P(PlannerContract, TheSameSeedGivesTheSameAnswer) {
  wall(2);
  const PlanResult a = make(7)->solve(request({0, 0}, {11, 7}));
  const PlanResult b = make(7)->solve(request({0, 0}, {11, 7}));
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.cost.total, b.cost.total);
}

TEST_P(PlannerContract, AnInterruptedSearchEndsWithTimeoutOrAValidPath) {
  // A planner polls the signal every so often; on this small map it may finish first. Either
  // way what it returns is a status the loop understands, never a path it cannot drive.
  wall(5);
  request_interrupt(2);
  const PlanResult r = make()->solve(request({0, 0}, {11, 7}));
  clear_interrupt();
  if (has_path(r.status)) {
    ASSERT_FALSE(r.path.empty());
    EXPECT_EQ(r.path.back(), (Cell{11, 7}));
    EXPECT_EQ(check_path(model_->spec.cost, lat_, r.path), PathCheck::Ok);
  } else {
    EXPECT_EQ(r.status, PlanStatus::Timeout) << to_string(r.status);
  }
}

INSTANTIATE_TEST_SUITE_P(EveryName, PlannerContract, ::testing::ValuesIn(contract_names()),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string n = i.param;
                           for (char& c : n) {
                             if (c == '-' || c == '.') c = '_';
                           }
                           return n;
                         });

}  // namespace
}  // namespace dmiasim
