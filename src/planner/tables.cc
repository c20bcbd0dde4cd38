#include "planner/tables.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <variant>

#include "planner/factory.h"

namespace dmiasim {

namespace {

/// 100000 -> "100,000".
std::string grouped(long long v) {
  std::string digits = std::to_string(v < 0 ? -v : v);
  std::string out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return (v < 0 ? "-" : "") + out;
}

/// The shortest text of a number; whole numbers up to 1e15 without a fraction (grouped if asked).
std::string number_text(double v, bool group) {
  if (std::abs(v) < 1e15 && v == std::floor(v)) {
    const auto whole = static_cast<long long>(v);
    return group ? grouped(whole) : std::to_string(whole);
  }
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string code(const std::string& s) { return "`" + s + "`"; }

std::string names_text(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + code(n);
  return out;
}

std::string type_text(const ParamKey& k) {
  const std::string unit = k.unit.empty() ? "" : ", " + k.unit;
  switch (k.type) {
    case ParamType::Int: return "integer" + unit;
    case ParamType::Number: return "number" + unit;
    case ParamType::Name: return "name";
    case ParamType::IntOrAuto: return "`auto` or integer" + unit;
  }
  return "";
}

std::string default_text(const ParamKey& k) {
  if (const auto* i = std::get_if<long long>(&k.default_value)) return code(std::to_string(*i));
  if (const auto* d = std::get_if<double>(&k.default_value)) return code(number_text(*d, false));
  return code(std::get<std::string>(k.default_value));
}

std::string allowed_text(const ParamKey& k) {
  const std::string lo = k.at_least.empty() ? grouped(k.int_lo) : code(k.at_least);
  switch (k.type) {
    case ParamType::Int: return lo + " to " + grouped(k.int_hi);
    case ParamType::Number: return number_text(k.lo, true) + " to " + number_text(k.hi, true);
    case ParamType::Name: return names_text(k.names);
    case ParamType::IntOrAuto: return "`auto`, or " + lo + " to " + grouped(k.int_hi);
  }
  return "";
}

/// A table cell: no line breaks, no bare '|'.
std::string cell(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\n') {
      out += ' ';
    } else if (s[i] == '|' && (i == 0 || s[i - 1] != '\\')) {
      out += "\\|";
    } else {
      out += s[i];
    }
  }
  return out;
}

std::string planners_table() {
  std::string t =
      "| planner | own section | scenario keys it reads | reads R | exact | note |\n"
      "|---|---|---|---|---|---|\n";
  for (const std::string& name : planner_names()) {
    const std::optional<PlannerInfo> info = planner_info(name);
    if (!info) continue;
    std::string reads;
    for (const std::string& r : info->reads) reads += (reads.empty() ? "" : ", ") + code(r);
    for (const std::string& r : info->ignores) reads += " (not " + code(r) + ")";
    t += "| " + code(name) + " | " + (info->section ? code("planner." + info->section->name) : std::string("none")) +
         " | " + (reads.empty() ? std::string("none") : reads) + " | " + (info->reads_danger_radius ? "yes" : "no") +
         " | " + (info->exact ? "yes" : "no") + " | " +
         cell(info->budget_reference.empty() ? info->note
                                             : "under equal budgets it gets what " + code(info->budget_reference) +
                                                   " used" + (info->note.empty() ? "" : "; " + info->note)) +
         " |\n";
  }
  return t;
}

std::string section_table() {
  const PlannerCatalog c = planner_catalog();
  std::string t = "| key | type | default | allowed |\n|---|---|---|---|\n";
  t += "| `algorithm` | name | " + code(c.default_name) + " | " + names_text(c.names) + " |\n";
  for (const SectionSchema& s : c.sections) {
    t += "| " + code(s.name) + " | map | see [Planner parameters](#planner-parameters) | " + cell(s.help) + " |\n";
  }
  return t;
}

std::string parameters_table() {
  const PlannerCatalog c = planner_catalog();
  // Every key once, in the order the sections first list it, with the sections that have it.
  std::vector<std::pair<ParamKey, std::vector<std::string>>> keys;
  for (const SectionSchema& s : c.sections) {
    for (const std::string& name : s.allowed_keys()) {
      const ParamKey* k = s.find(name);
      auto it = std::find_if(keys.begin(), keys.end(), [&](const auto& e) { return e.first.name == name; });
      if (it == keys.end()) {
        keys.emplace_back(*k, std::vector<std::string>{s.name});
      } else {
        it->second.push_back(s.name);
      }
    }
  }
  std::string t = "| key | in | paper | type | default | allowed | meaning |\n|---|---|---|---|---|---|---|\n";
  for (const auto& [k, in] : keys) {
    std::string where;
    for (const std::string& s : in) where += (where.empty() ? "" : ", ") + code(s);
    t += "| " + code(k.name) + " | " + where + " | " + cell(k.paper) + " | " + type_text(k) + " | " + default_text(k) +
         " | " + allowed_text(k) + " | " + cell(k.help) + " |\n";
  }
  return t;
}

}  // namespace

std::vector<std::string> planner_table_names() { return {"planners", "section", "parameters"}; }

std::string planner_table_markdown(const std::string& table) {
  if (table == "planners") return planners_table();
  if (table == "section") return section_table();
  if (table == "parameters") return parameters_table();
  throw std::invalid_argument("no planner table '" + table + "'");
}

std::string planner_list_text() {
  std::string out;
  for (const std::string& name : planner_names()) {
    const std::optional<SectionSchema> s = planner_section(name);
    out += name;
    if (s) out += "  (planner." + s->name + ": " + std::to_string(s->keys.size()) + " keys)";
    if (is_registered_planner(name)) out += "  [registered]";
    out += "\n";
  }
  return out;
}

}  // namespace dmiasim
