// --set overrides: `a.b[2].c=value` applied to the YAML tree before validation, so an override
// is checked exactly like the file's own keys.
#include "scenario/load/internal.h"

#include <charconv>

namespace dmiasim::load {

namespace {

struct PathStep {
  bool is_index = false;
  std::string key;
  std::size_t index = 0;
};

std::vector<PathStep> parse_key_path(const std::string& path) {
  auto bad = [&]() {
    throw InputError({kSetFile, 0, 0}, path, "bad key path",
                     "write keys separated by dots and list entries as [index], e.g. obstacles[2].crawler.move_probability");
  };
  std::vector<PathStep> steps;
  std::size_t i = 0;
  if (path.empty()) bad();
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1 || steps.empty()) bad();
      std::size_t idx = 0;
      const auto res = std::from_chars(path.data() + i + 1, path.data() + close, idx);
      if (res.ec != std::errc() || res.ptr != path.data() + close) bad();
      steps.push_back({true, "", idx});
      i = close + 1;
      if (i < path.size() && path[i] == '.') {
        ++i;
        if (i == path.size()) bad();
      } else if (i < path.size() && path[i] != '[') {
        bad();
      }
    } else {
      std::size_t end = i;
      while (end < path.size() && path[end] != '.' && path[end] != '[') ++end;
      if (end == i) bad();
      steps.push_back({false, path.substr(i, end - i), 0});
      i = end;
      if (i < path.size() && path[i] == '.') {
        ++i;
        if (i == path.size()) bad();
      }
    }
  }
  return steps;
}

void mark_tree(Reader& r, const YAML::Node& n) {
  r.mark_override(n);
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) mark_tree(r, n[i]);
  } else if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) {
      r.mark_override(it->first);
      mark_tree(r, it->second);
    }
  }
}

/// Marks the key node of `key` in map `m` as coming from --set.
void mark_key(Reader& r, const YAML::Node& m, const std::string& key) {
  for (auto it = m.begin(); it != m.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) r.mark_override(it->first);
  }
}

/// The file's node `n` (at `path`, empty for the top level) cannot take the override `key_path`:
/// the error points at the file, where the shape is written, and names the override (which may
/// come from --set or from a flag such as --frames, so it is named by its key).
[[noreturn]] void clash_with_file(const Reader& r, const YAML::Node& n, const std::string& path,
                                  const std::string& key_path, const char* wanted, const char* action) {
  const std::string what = path.empty() ? "the scenario" : path;
  r.fail(n, path,
         what + " is " + describe(n) + ", not " + wanted + ", so the override of " + key_path + " cannot " + action,
         "write " + what + " as " + wanted + " in the file, or leave that override out");
}

}  // namespace

void apply_override(YAML::Node& root, Reader& r, const std::string& key_path, const std::string& value_text) {
  const std::vector<PathStep> steps = parse_key_path(key_path);
  const YAML::Node value = parse_yaml(value_text, kSetFile, key_path);
  YAML::Node cur;
  cur.reset(root);
  std::string done;
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const PathStep& step = steps[s];
    const bool last = s + 1 == steps.size();
    if (step.is_index) {
      const std::string here = index_path(done, step.index);
      if (!cur.IsSequence()) {
        if (!r.from_override(cur)) clash_with_file(r, cur, done, key_path, "a list", "index into it");
        throw InputError({kSetFile, 0, 0}, here, done + " is " + describe(cur) + ", not a list",
                         "index only into lists");
      }
      if (step.index >= cur.size()) {
        throw InputError({kSetFile, 0, 0}, here, "index " + std::to_string(step.index) + " is out of range",
                         "the list has " + std::to_string(cur.size()) + " entries");
      }
      if (last) {
        cur[step.index] = value;
      } else {
        YAML::Node next = cur[step.index];
        cur.reset(next);
      }
      done = here;
      continue;
    }
    const std::string here = join_path(done, step.key);
    if (cur.IsNull()) {  // e.g. `expect:` written empty
      cur = YAML::Node(YAML::NodeType::Map);
      r.mark_override(cur);
    }
    if (!cur.IsMap()) {
      if (!r.from_override(cur)) clash_with_file(r, cur, done, key_path, "a map", "set a key inside it");
      throw InputError({kSetFile, 0, 0}, here, (done.empty() ? "the scenario" : done) + " is " + describe(cur) + ", not a map",
                       "set keys only inside maps");
    }
    const YAML::Node& view = cur;  // const lookup: does not insert the key
    const bool existed = static_cast<bool>(view[step.key]);
    if (!existed && !last && steps[s + 1].is_index) {
      throw InputError({kSetFile, 0, 0}, here, "no such list in the scenario", "an index needs a list that exists");
    }
    if (last) {
      cur[step.key] = value;
    } else if (!existed) {
      cur[step.key] = YAML::Node(YAML::NodeType::Map);
      r.mark_override(cur[step.key]);
    }
    if (!existed) mark_key(r, cur, step.key);
    if (!last) {
      YAML::Node next = cur[step.key];
      cur.reset(next);
    }
    done = here;
  }
  mark_tree(r, value);
}

}  // namespace dmiasim::load
