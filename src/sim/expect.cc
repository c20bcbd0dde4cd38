#include "sim/expect.h"

#include <sstream>

#include <nlohmann/json.hpp>

namespace dmiasim {
namespace {

template <class T>
std::string str(const T& v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

ExpectReport check_expectations(const ExpectSpec& e, const RunResult& r) {
  ExpectReport rep;
  auto check = [&rep](bool pass, const std::string& key, const std::string& want, const std::string& got) {
    ++rep.checked;
    if (!pass) rep.failures.push_back("expect." + key + ": expected " + want + ", got " + got);
  };
  if (e.outcome) check(*e.outcome == r.outcome, "outcome", *e.outcome, r.outcome);
  if (e.collisions_max) check(r.collisions <= *e.collisions_max, "collisions_max", "<= " + str(*e.collisions_max), str(r.collisions));
  if (e.replans_min) check(r.replans >= *e.replans_min, "replans_min", ">= " + str(*e.replans_min), str(r.replans));
  if (e.replans_max) check(r.replans <= *e.replans_max, "replans_max", "<= " + str(*e.replans_max), str(r.replans));
  if (e.f_max) check(r.f <= *e.f_max, "f_max", "<= " + str(*e.f_max), str(r.f));
  if (e.steps_max) check(r.steps <= *e.steps_max, "steps_max", "<= " + str(*e.steps_max), str(r.steps));
  if (e.fallbacks_max) check(r.fallbacks <= *e.fallbacks_max, "fallbacks_max", "<= " + str(*e.fallbacks_max), str(r.fallbacks));
  if (e.infeasible_max) {
    check(r.infeasible <= *e.infeasible_max, "infeasible_max", "<= " + str(*e.infeasible_max), str(r.infeasible));
  }
  if (e.danger_replans_min) {
    check(r.danger_replans >= *e.danger_replans_min, "danger_replans_min", ">= " + str(*e.danger_replans_min),
          str(r.danger_replans));
  }
  return rep;
}

RunResult run_result_from_summary(const nlohmann::json& summary) {
  // value() with a default: a summary from an older dmiasim lacks the newer keys.
  RunResult r;
  r.outcome = summary.value("outcome", "");
  r.collisions = summary.value("collisions", nlohmann::json::object()).value("count", 0L);
  r.replans = summary.value("replans", 0L);
  r.f = summary.value("executed", nlohmann::json::object()).value("F", 0.0);
  r.steps = summary.value("steps", 0L);
  r.fallbacks = summary.value("fallbacks", 0L);
  r.infeasible = summary.value("infeasible_events", 0L);
  r.danger_replans = summary.value("danger_signals", 0L);
  return r;
}

}  // namespace dmiasim
