#include "sweep/grid.h"

#include <charconv>
#include <set>
#include <utility>

#include "core/error.h"
#include "planner/factory.h"
#include "sim/sha256.h"

namespace dmiasim {
namespace {

InputError set_error(const std::string& key, const std::string& problem, const std::string& fix) {
  return InputError({"--set", 0, 0}, key, problem, fix);
}

}  // namespace

std::vector<std::string> split_values(const std::string& key, const std::string& list) {
  std::vector<std::string> out;
  std::string cur;
  std::vector<char> open;  // the closing brackets we wait for
  char quote = 0;
  auto finish = [&] {
    if (cur.empty()) {
      throw set_error(key, "'" + list + "' has an empty value", "separate values with single commas, e.g. 2,4,8");
    }
    out.push_back(cur);
    cur.clear();
  };
  for (char c : list) {
    if (quote != 0) {
      if (c == quote) quote = 0;
      cur += c;
      continue;
    }
    if (c == '\'' || c == '"') {
      quote = c;
    } else if (c == '[' || c == '{') {
      open.push_back(c == '[' ? ']' : '}');
    } else if (c == ']' || c == '}') {
      if (open.empty() || open.back() != c) {
        throw set_error(key, "'" + list + "' has an unmatched '" + std::string(1, c) + "'",
                        "balance the brackets of each value, e.g. robot.goal=[5,6],[7,8]");
      }
      open.pop_back();
    } else if (c == ',' && open.empty()) {
      finish();
      continue;
    }
    cur += c;
  }
  if (!open.empty() || quote != 0) {
    throw set_error(key, "'" + list + "' has an unclosed " + (quote != 0 ? "quote" : "bracket"),
                    "close every bracket and quote of each value");
  }
  finish();
  return out;
}

SweepAxis parse_axis(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError({"--set", 0, 0}, "", "'" + text + "' is not KEY.PATH=VALUES",
                     "write e.g. --set planner.dmia.danger_radius=2,4,8");
  }
  SweepAxis a;
  a.key = text.substr(0, eq);
  a.values = split_values(a.key, text.substr(eq + 1));
  return a;
}

void check_axes(const std::vector<SweepAxis>& axes) {
  std::set<std::string> seen;
  for (const SweepAxis& a : axes) {
    if (a.key == "seed") {
      throw set_error(a.key, "the seed is swept by --seeds", "use --seeds 1-20 instead of --set seed=...");
    }
    if (!seen.insert(a.key).second) {
      throw set_error(a.key, "the key is given twice", "put all its values in one --set, e.g. " + a.key + "=1,2,3");
    }
    std::set<std::string> values;
    for (const std::string& v : a.values) {
      if (!values.insert(v).second) throw set_error(a.key, "value '" + v + "' is given twice", "list each value once");
    }
  }
}

std::vector<Params> combinations(const std::vector<SweepAxis>& axes) {
  std::vector<Params> out(1);
  for (const SweepAxis& a : axes) {
    std::vector<Params> next;
    next.reserve(out.size() * a.values.size());
    for (const Params& p : out) {
      for (const std::string& v : a.values) {
        Params q = p;
        q.emplace_back(a.key, v);
        next.push_back(std::move(q));
      }
    }
    out = std::move(next);
  }
  return out;
}

nlohmann::json params_json(const Params& params) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : params) j[k] = v;
  return j;
}

std::string run_id(const Params& params, std::uint64_t seed) {
  const nlohmann::json key = {{"params", params_json(params)}, {"seed", seed}};
  return sha256_hex(key.dump()).substr(0, 16);
}

std::vector<SweepRun> expand(const std::vector<SweepAxis>& axes, const std::vector<std::uint64_t>& seeds) {
  const std::vector<Params> combos = combinations(axes);
  std::vector<SweepRun> runs;
  runs.reserve(combos.size() * seeds.size());
  for (std::size_t c = 0; c < combos.size(); ++c) {
    for (std::uint64_t seed : seeds) {
      SweepRun r;
      r.index = runs.size();
      r.combination = c;
      r.params = combos[c];
      r.seed = seed;
      r.id = run_id(r.params, seed);
      runs.push_back(std::move(r));
    }
  }
  return runs;
}

bool key_applies(const std::string& key, const std::string& algorithm) {
  return planner_reads_key(algorithm, key);  // who reads what: each planner's registry entry
}

SweepGrid::SweepGrid(std::vector<SweepAxis> axes, std::vector<std::uint64_t> seeds, std::string base_algorithm)
    : axes_(std::move(axes)), seeds_(std::move(seeds)), base_algorithm_(std::move(base_algorithm)) {
  for (const SweepAxis& a : axes_) {
    if (a.values.empty() || combinations_ > kMaxSweepRuns / a.values.size()) {
      throw set_error(a.key, "the --set lists make more than " + std::to_string(kMaxSweepRuns) + " combinations",
                      "split the sweep into several (e.g. one per value of the first --set)");
    }
    combinations_ *= a.values.size();
  }
  if (!seeds_.empty() && combinations_ > kMaxSweepRuns / seeds_.size()) {
    throw set_error("", "the sweep has more than " + std::to_string(kMaxSweepRuns) + " runs (combinations x seeds)",
                    "split the sweep into several, or use fewer seeds");
  }
}

Params SweepGrid::combination(std::size_t c) const {
  Params p(axes_.size());
  for (std::size_t k = axes_.size(); k-- > 0;) {  // the last axis varies fastest
    const SweepAxis& a = axes_[k];
    p[k] = {a.key, a.values[c % a.values.size()]};
    c /= a.values.size();
  }
  return p;
}

SweepRun SweepGrid::run(std::size_t index) const {
  SweepRun r;
  r.index = index;
  r.combination = index / seeds_.size();
  r.seed = seeds_[index % seeds_.size()];
  const Params all = combination(r.combination);
  std::string algorithm = base_algorithm_;
  for (const auto& [k, v] : all) {
    if (k == "planner.algorithm") algorithm = v;
  }
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (key_applies(all[k].first, algorithm)) {
      r.params.push_back(all[k]);
    } else if (all[k].second != axes_[k].values.front()) {
      r.duplicate = true;
    }
  }
  r.id = run_id(r.params, r.seed);
  return r;
}

Shard parse_shard(const std::string& text) {
  auto bad = [&](const std::string& problem) {
    return InputError({}, "--shard", "'" + text + "' " + problem, "write K/N with 1 <= K <= N, e.g. --shard 2/8");
  };
  const auto slash = text.find('/');
  if (slash == std::string::npos) throw bad("is not K/N");
  auto number = [&](std::string_view s) {
    std::size_t v = 0;
    const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size()) throw bad("is not K/N");
    return v;
  };
  Shard s;
  s.k = number(std::string_view(text).substr(0, slash));
  s.n = number(std::string_view(text).substr(slash + 1));
  if (s.n < 1) throw bad("has N < 1");
  if (s.k < 1 || s.k > s.n) throw bad("has K outside 1..N");
  return s;
}

}  // namespace dmiasim
