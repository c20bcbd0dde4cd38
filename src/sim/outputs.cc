#include "sim/outputs.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <utility>

#include "lattice/pgm.h"
#include "planner/factory.h"
#include "scenario/loader.h"
#include "sim/sha256.h"

namespace dmiasim {
namespace fs = std::filesystem;

namespace {

nlohmann::json cells_json(const std::vector<Cell>& cells) {
  nlohmann::json a = nlohmann::json::array();
  for (Cell c : cells) a.push_back({c.x, c.y});
  return a;
}

nlohmann::json cost_json(const CostBreakdown& c) {
  nlohmann::json j = {{"distance", c.distance}, {"turns", c.turns}, {"clearance", c.clearance}};
  if (c.banded) j["clearance_band"] = c.band;  // only on a lattice with an inflation band
  j["total"] = c.total;
  return j;
}

std::FILE* open_or_throw(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) throw OutputError("cannot create " + path + ": " + std::strerror(errno));
  return f;
}

void write_line(std::FILE* f, const std::string& line, const char* what) {
  if (std::fputs(line.c_str(), f) < 0 || std::fputc('\n', f) == EOF || std::fflush(f) != 0) {
    throw OutputError(std::string("cannot write ") + what + ": " + std::strerror(errno));
  }
}

std::string padded(long v, int width) {
  std::string s = std::to_string(v);
  if (static_cast<int>(s.size()) < width) s.insert(0, static_cast<std::size_t>(width) - s.size(), '0');
  return s;
}

}  // namespace

std::string default_output_dir(const ScenarioSpec& spec) { return "out/" + name_slug(spec.name); }

std::string name_slug(std::string_view name) {
  constexpr std::size_t kMaxSlugBytes = 100;  // leaves room for prefixes and the .tmp-<pid> suffix
  std::string out;
  for (char ch : name.substr(0, kMaxSlugBytes)) {
    const auto u = static_cast<unsigned char>(ch);
    const bool keep = (u >= 'a' && u <= 'z') || (u >= 'A' && u <= 'Z') || (u >= '0' && u <= '9') || u == '-' ||
                      u == '_' || (u == '.' && !out.empty());
    out += keep ? ch : '_';
  }
  return out.empty() ? std::string("scenario") : out;
}

std::string display_name(std::string_view name) {
  std::string out;
  char buf[16];
  for (std::size_t i = 0; i < name.size(); ++i) {
    const auto u = static_cast<unsigned char>(name[i]);
    if (u < 0x20 || u == 0x7f) {
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
      continue;
    }
    // C1 controls (U+0080-U+009F, encoded C2 80-9F) and the bidi controls (E2 80 8E/8F/AA-AE,
    // E2 81 A6-A9): decoded just enough to recognise them.
    if (u == 0xC2 && i + 1 < name.size() && static_cast<unsigned char>(name[i + 1]) >= 0x80 &&
        static_cast<unsigned char>(name[i + 1]) <= 0x9F) {
      std::snprintf(buf, sizeof buf, "\\u{%04X}", static_cast<unsigned char>(name[i + 1]));
      out += buf;
      ++i;
      continue;
    }
    if (u == 0xE2 && i + 2 < name.size()) {
      const auto b1 = static_cast<unsigned char>(name[i + 1]), b2 = static_cast<unsigned char>(name[i + 2]);
      const unsigned cp = 0x2000u + ((b1 & 0x3Fu) << 6) + (b2 & 0x3Fu);
      const bool bidi = (b1 == 0x80 || b1 == 0x81) &&
                        (cp == 0x200E || cp == 0x200F || (cp >= 0x202A && cp <= 0x202E) || (cp >= 0x2066 && cp <= 0x2069));
      if (bidi) {
        std::snprintf(buf, sizeof buf, "\\u{%04X}", cp);
        out += buf;
        i += 2;
        continue;
      }
    }
    out += name[i];
  }
  return out;
}

namespace {

/// The path without trailing slashes ("res/" -> "res"); "/" stays "/".
std::string without_trailing_slashes(std::string dir) {
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  return dir;
}

bool is_dot_name(const fs::path& p) {
  const std::string f = p.filename().string();
  return f.empty() || f == "." || f == "..";
}

/// True for a folder that is empty or holds `marker`: one an earlier run of ours made.
bool replaceable_folder(const fs::path& dir, const std::string& marker) {
  std::error_code ec;
  if (fs::is_empty(dir, ec) && !ec) return true;
  return !marker.empty() && fs::is_regular_file(dir / marker, ec);
}

/// A fresh name beside `dir` with the given suffix (".tmp-<pid>"), shortened to fit NAME_MAX.
std::string sibling_name(const std::string& dir, const std::string& suffix, int attempt) {
  constexpr std::size_t kNameMax = 255;
  const fs::path p(dir);
  std::string base = p.filename().string();
  std::string tail = suffix;
  if (attempt > 1) tail.append("-").append(std::to_string(attempt));  // append(): GCC 12 -Wrestrict false positive on "-" + str
  if (base.size() + tail.size() > kNameMax) base.resize(kNameMax - tail.size());
  return (p.parent_path() / (base + tail)).string();
}

}  // namespace

std::string checked_output_dir(const std::string& dir_in, bool force, const std::string& marker) {
  const std::string dir = without_trailing_slashes(dir_in);
  if (dir.empty()) throw OutputError("the output folder is empty; give a folder name");
  if (dir == "/" || is_dot_name(fs::path(dir))) {
    throw OutputError(dir_in + " names no new folder (it is ., .. or /); give a folder name such as out/run1");
  }
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (fs::exists(st) || fs::is_symlink(st)) {
    if (!fs::is_directory(fs::status(dir, ec))) {
      throw OutputError(dir + " exists and is not a folder; it is never replaced (not even with --force): "
                        "choose another --out");
    }
    if (!force) throw OutputError(dir + " exists; use --force to replace it");
    if (!replaceable_folder(dir, marker)) {
      throw OutputError(dir + " is a folder that holds no earlier output (no " + marker +
                        "); --force replaces only those: remove it yourself or choose another --out");
    }
  }
  return dir;
}

std::string make_temp_dir(const std::string& dir) {
  const std::string suffix = ".tmp-" + std::to_string(::getpid());
  std::error_code ec;
  const fs::path parent = fs::path(dir).parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);
  for (int attempt = 1; attempt <= 1000; ++attempt) {
    const std::string tmp = sibling_name(dir, suffix, attempt);
    ec.clear();
    if (fs::create_directory(tmp, ec)) return tmp;
    if (ec) throw OutputError("cannot create " + tmp + ": " + ec.message());
    // it existed (a stale one of a dead process with our pid): leave it, take the next name
  }
  throw OutputError("cannot create a temporary folder beside " + dir + ": 1000 names taken");
}

void publish_dir(const std::string& tmp, const std::string& dir, bool force, const std::string& marker) {
  std::error_code ec;
  // With force, the old folder is moved aside first and removed only once the new one is in
  // place, so a failed rename leaves the old run where it was.
  std::string old_dir;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (fs::exists(st) || fs::is_symlink(st)) {
    checked_output_dir(dir, force, marker);  // a file, or a folder not ours: never replaced
    const std::string suffix = ".old-" + std::to_string(::getpid());
    for (int attempt = 1; attempt <= 1000 && old_dir.empty(); ++attempt) {
      const std::string candidate = sibling_name(dir, suffix, attempt);
      const fs::file_status cst = fs::symlink_status(candidate, ec);
      if (!fs::exists(cst) && !fs::is_symlink(cst)) old_dir = candidate;
    }
    if (old_dir.empty()) throw OutputError("cannot move " + dir + " aside: 1000 names taken");
    fs::rename(dir, old_dir, ec);
    if (ec) throw OutputError("cannot move " + dir + " aside to replace it: " + ec.message());
  }
  // Test seam (tests/app/output_errors_test.cc): with DMIASIM_TEST_FAIL_FINAL_RENAME set, this
  // rename fails as a refusing file system's would, so the put-back of the old run is tested.
  if (std::getenv("DMIASIM_TEST_FAIL_FINAL_RENAME") != nullptr) {
    ec = std::make_error_code(std::errc::permission_denied);
  } else {
    fs::rename(tmp, dir, ec);
  }
  if (ec) {
    const std::string why = ec.message();
    if (!old_dir.empty()) fs::rename(old_dir, dir, ec);
    throw OutputError("cannot rename " + tmp + " to " + dir + ": " + why);
  }
  if (!old_dir.empty()) fs::remove_all(old_dir, ec);
}

WallStats wall_stats(std::vector<double> wall_ms) {
  WallStats w;
  if (wall_ms.empty()) return w;
  std::sort(wall_ms.begin(), wall_ms.end());
  for (double v : wall_ms) w.total_ms += v;
  const std::size_t n = wall_ms.size();
  w.median_ms = n % 2 == 1 ? wall_ms[n / 2] : 0.5 * (wall_ms[n / 2 - 1] + wall_ms[n / 2]);
  // Nearest-rank 95th percentile.
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(n)));
  w.p95_ms = wall_ms[std::max<std::size_t>(rank, 1) - 1];
  w.max_ms = wall_ms.back();
  return w;
}

std::string event_stem(const PlanEvent& ev) {
  return "event_" + padded(ev.index, 4) + "_step_" + padded(ev.step, 5);
}

std::string step_stem(long step) { return "step_" + padded(step, 5); }

nlohmann::json event_json(const PlanEvent& ev, const std::string& lattice_file) {
  const PlanResult& r = ev.result;
  nlohmann::json j;
  j["event"] = ev.index;
  j["step"] = ev.step;
  j["time_s"] = ev.time_s;
  j["trigger"] = std::string(to_string(ev.trigger));
  j["start"] = {ev.start.x, ev.start.y};
  j["danger_points"] = cells_json(ev.danger.points);
  j["danger_path_indices"] = ev.danger.path_indices;
  j["danger_radius"] = ev.danger.radius;
  // Whether the event started from the last event's infeasible best (kept, never driven).
  j["memory_infeasible"] = ev.memory_infeasible;
  j["planner"] = ev.planner;
  j["status"] = std::string(to_string(r.status));
  j["wall_ms"] = r.wall_ms;
  j["iterations"] = r.iterations;
  j["generations"] = r.generations;
  j["radius_used"] = r.radius_used;
  j["evaluations"] = r.evaluations;
  j["global_fallback"] = r.global_fallback;
  j["local_searches"] = r.local_searches;
  j["exact_searches"] = r.exact_searches;
  j["walk_steps"] = r.walk_steps;
  j["reachability_checks"] = r.reachability_checks;
  j["first_feasible_generation"] = r.first_feasible_generation;
  j["stop"] = r.stop;
  j["best_f_per_generation"] = r.best_f_per_generation;
  j["path"] = cells_json(has_path(r.status) ? r.path : Path{});
  // An infeasible answer is never driven; its antibody (the next event's memory cell) is kept.
  j["infeasible_path"] = cells_json(r.status == PlanStatus::Infeasible ? r.path : Path{});
  j["violations"] = r.violations;
  j["cost"] = cost_json(r.cost);
  j["lattice"] = lattice_file.empty() ? nlohmann::json(nullptr) : nlohmann::json(lattice_file);
  return j;
}

namespace {
// In the order of FramesMode, as output.frames spells them.
constexpr std::array<std::string_view, 3> kFramesModeNames = {"none", "events", "every"};
}  // namespace

std::string_view frames_mode_name(FramesMode mode) { return kFramesModeNames[static_cast<std::size_t>(mode)]; }

std::optional<FramesMode> frames_mode_named(std::string_view name) {
  for (std::size_t i = 0; i < kFramesModeNames.size(); ++i) {
    if (name == kFramesModeNames[i]) return static_cast<FramesMode>(i);
  }
  return std::nullopt;
}

OutputOptions output_options(const OutputSpec& output, const OutputChoices& choices, std::string dir, bool force,
                             std::string version) {
  OutputOptions o;
  o.dir = std::move(dir);
  o.force = force;
  o.frames = choices.frames.value_or(output.frames);
  o.dump_lattice = choices.dump_lattice.value_or(output.dump_lattice);
  o.version = std::move(version);
  return o;
}

nlohmann::json summary_json(const Simulation& sim, const std::string& version, const OutputOptions* written) {
  const Model& m = sim.model();
  const SimState& s = sim.state();
  nlohmann::json effective = spec_to_json(complete_planner_spec(m.spec));  // a spec built in code too
  if (written != nullptr) {
    // What this run wrote, whoever chose it: the file, run --frames / --dump-lattice, sweep's
    // frames mode or Python's run(frames=...). The hash below does not cover it.
    nlohmann::json& output = effective["output"];
    output["frames"] = frames_mode_name(written->frames);
    output["dump_lattice"] = written->dump_lattice;
  }
  nlohmann::json j;
  j["version"] = version;
  j["scenario_file"] = m.spec.source_file;
  j["scenario"] = effective;
  // The hash names what decides the results; the output section (frames, their size, lattice
  // dumps) is left out, so runs that differ only in what they write carry the same hash.
  nlohmann::json inputs = effective;
  inputs.erase("output");
  j["scenario_sha256"] = sha256_hex(inputs.dump());
  j["seed"] = m.spec.seed;
  j["planner"] = std::string(sim.planner().name());
  j["outcome"] = std::string(to_string(s.outcome));
  // Why the run ended early (no_path at step 0, error); null otherwise.
  j["outcome_reason"] = s.outcome_reason.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.outcome_reason);
  j["steps"] = s.step;
  j["sim_time_s"] = s.time_s;
  nlohmann::json list = nlohmann::json::array();
  for (const Collision& c : s.collisions) {
    list.push_back({{"step", c.step}, {"obstacle", c.id}, {"kind", std::string(to_string(c.kind))}});
  }
  // count = robot + obstacle (the total, as before the split); list holds the first
  // kMaxListedCollisions, list_complete says whether that is all of them.
  j["collisions"] = {{"count", s.collisions_total},
                     {"robot", s.collisions_robot},
                     {"obstacle", s.collisions_obstacle},
                     {"list", list},
                     {"list_complete", static_cast<long>(s.collisions.size()) == s.collisions_total}};
  const double dt_s = m.spec.dt_s;
  auto seconds = [dt_s](long steps) { return std::round(static_cast<double>(steps) * dt_s * 1e9) / 1e9; };
  j["waits"] = {{"steps", s.wait_steps},
                {"time_s", seconds(s.wait_steps)},
                {"occupied_steps", s.wait_steps_occupied},
                {"no_path_steps", s.wait_steps_no_path},
                {"infeasible_steps", s.wait_steps_infeasible}};
  j["danger_signals"] = s.danger_signals;
  j["replans"] = s.replans;
  j["executed"] = {{"distance", s.executed.distance},
                   {"turns", s.executed.turns},
                   {"clearance", s.executed.clearance},
                   {"F", s.executed.total},
                   {"cells", s.cells_entered}};
  if (s.executed.banded) j["executed"]["clearance_band"] = s.executed.band;
  const WallStats w = wall_stats(s.plan_wall_ms);
  j["planner_wall_ms"] = {{"total_ms", w.total_ms}, {"median_ms", w.median_ms}, {"p95_ms", w.p95_ms}, {"max_ms", w.max_ms}};
  j["events"] = s.events;
  // Every fallback, infeasible event and affinity evaluation is counted, so no planner's work hides; the counts
  // agree with events.jsonl line by line.
  std::vector<long> per_event = s.plan_evaluations;
  std::sort(per_event.begin(), per_event.end());
  const std::size_t n = per_event.size();
  const double median = n == 0 ? 0.0 : n % 2 == 1 ? static_cast<double>(per_event[n / 2])
                                                  : 0.5 * static_cast<double>(per_event[n / 2 - 1] + per_event[n / 2]);
  j["fallbacks"] = s.fallbacks;
  j["infeasible_events"] = s.infeasible_events;
  j["searches"] = {{"local", s.local_searches}, {"exact", s.exact_searches}};
  j["walk_steps"] = s.walk_steps;
  j["reachability_checks"] = s.reachability_checks;
  j["evaluations"] = {{"total", s.evaluations}, {"median_per_event", median}};
  if (s.outcome == Outcome::PlannerError) j["error"] = s.error;  // only then: other summaries unchanged
  return j;
}

RunWriter::RunWriter(OutputOptions options) : opt_(std::move(options)) {
  opt_.dir = without_trailing_slashes(opt_.dir);
  tmp_dir_ = make_temp_dir(opt_.dir);
  std::error_code ec;
  try {
    if (opt_.dump_lattice) fs::create_directories(tmp_dir_ + "/lattice", ec);
    if (!ec && opt_.frames != FramesMode::None) fs::create_directories(tmp_dir_ + "/frames", ec);
    if (ec) throw OutputError("cannot create a folder in " + tmp_dir_ + ": " + ec.message());
    events_ = open_or_throw(tmp_dir_ + "/events.jsonl");
    trajectory_ = open_or_throw(tmp_dir_ + "/trajectory.csv");
    write_line(trajectory_, "step,time_s,x_m,y_m,cell_x,cell_y,wait", "trajectory.csv");
  } catch (...) {
    // The destructor does not run for a half-made object: close and remove here.
    close_files();
    fs::remove_all(tmp_dir_, ec);
    throw;
  }
}

void RunWriter::close_files() {
  if (events_ != nullptr) std::fclose(events_);
  if (trajectory_ != nullptr) std::fclose(trajectory_);
  events_ = trajectory_ = nullptr;
}

RunWriter::~RunWriter() {
  close_files();
  if (!finished_) {
    if (opt_.frame_sync) {
      try {
        opt_.frame_sync();  // no frame may still be written into the folder removed below
      } catch (...) {
      }
    }
    std::error_code ec;
    fs::remove_all(tmp_dir_, ec);
  }
}

void RunWriter::write_frame(const Snapshot& snap, const std::string& name) {
  if (!opt_.frame_writer) return;
  opt_.frame_writer(snap, tmp_dir_ + "/frames/" + name + ".png");
}

void RunWriter::on_event(const Simulation& sim, const PlanEvent& ev) {
  std::string lattice_file;
  if (opt_.dump_lattice) {
    lattice_file = "lattice/" + event_stem(ev) + ".pgm";
    try {
      write_pgm(sim.state().lattice, tmp_dir_ + "/" + lattice_file);
    } catch (const std::runtime_error& e) {
      throw OutputError(e.what());
    }
  }
  write_line(events_, event_json(ev, lattice_file).dump(), "events.jsonl");
  if (opt_.frames != FramesMode::None) write_frame(sim.snapshot(&ev), event_stem(ev));
}

void RunWriter::on_step(const Simulation& sim) {
  const SimProgress& s = sim.progress();  // a row reads no cell: the deferred bodies can wait
  // One row per step, so it is kept cheap: std::to_chars writes the characters printf's %ld, %.6f
  // and %d would, and the row stays in the stream's buffer (a flush per row was a write() system
  // call per step). A failed write shows when the buffer is written out, here or at the checked
  // fclose in finish().
  char line[201];
  char* p = line;
  char* const end = line + 200;  // room for the '\n'
  bool fits = true;
  auto put = [&](auto value, auto... format) {
    const auto r = std::to_chars(p, end, value, format...);
    fits = fits && r.ec == std::errc{} && r.ptr != end;
    if (fits) {
      p = r.ptr;
      *p++ = ',';
    }
  };
  put(s.step);
  put(s.time_s, std::chars_format::fixed, 6);
  put(s.robot_m.x(), std::chars_format::fixed, 6);
  put(s.robot_m.y(), std::chars_format::fixed, 6);
  put(s.robot_cell.x);
  put(s.robot_cell.y);
  const std::string_view wait = to_string(s.waiting);
  if (fits && wait.size() <= static_cast<std::size_t>(end - p)) {
    p = std::copy(wait.begin(), wait.end(), p);
  } else {  // numbers far past a lattice's range: printf's row, as it always was
    std::snprintf(line, 200, "%ld,%.6f,%.6f,%.6f,%d,%d,%s", s.step, s.time_s, s.robot_m.x(), s.robot_m.y(),
                  s.robot_cell.x, s.robot_cell.y, std::string(wait).c_str());
    p = line + std::strlen(line);
  }
  *p++ = '\n';
  const auto n = static_cast<std::size_t>(p - line);
  if (std::fwrite(line, 1, n, trajectory_) != n) {
    throw OutputError(std::string("cannot write trajectory.csv: ") + std::strerror(errno));
  }
  if (opt_.frames == FramesMode::Every) write_frame(sim.snapshot(), step_stem(s.step));
}

nlohmann::json RunWriter::finish(const Simulation& sim) {
  if (opt_.frame_sync) opt_.frame_sync();  // every frame on disk (or its error) before the summary
  nlohmann::json summary = summary_json(sim, opt_.version, &opt_);
  const std::string path = tmp_dir_ + "/summary.json";
  std::FILE* f = open_or_throw(path);
  const std::string text = summary.dump(2) + "\n";
  int err = 0;
  if (std::fwrite(text.data(), 1, text.size(), f) != text.size()) err = errno != 0 ? errno : EIO;
  // A full disk may only show when the buffer is flushed at close.
  if (std::fclose(f) != 0 && err == 0) err = errno != 0 ? errno : EIO;
  if (err != 0) throw OutputError("cannot write summary.json (" + path + "): " + std::strerror(err));
  std::FILE* events = std::exchange(events_, nullptr);
  if (std::fclose(events) != 0) throw OutputError(std::string("cannot write events.jsonl: ") + std::strerror(errno));
  std::FILE* trajectory = std::exchange(trajectory_, nullptr);
  if (std::fclose(trajectory) != 0) throw OutputError(std::string("cannot write trajectory.csv: ") + std::strerror(errno));

  publish_dir(tmp_dir_, opt_.dir, opt_.force, "summary.json");
  finished_ = true;
  return summary;
}

nlohmann::json run_and_write(Simulation& sim, const OutputOptions& options) {
  RunWriter writer(options);
  struct Detach {
    Simulation& sim;
    SimObserver* observer;
    ~Detach() { sim.remove_observer(observer); }
  } detach{sim, &writer};
  sim.add_observer(&writer);
  sim.keep_events(false);  // streamed to events.jsonl as they happen; memory stays bounded
  sim.run();
  return writer.finish(sim);
}

}  // namespace dmiasim
