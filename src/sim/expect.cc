#include "sim/expect.h"

#include <sstream>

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
  return rep;
}

}  // namespace dmiasim
