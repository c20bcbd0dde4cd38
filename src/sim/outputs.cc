#include "sim/outputs.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <utility>

#include "lattice/pgm.h"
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
  return {{"distance", c.distance}, {"turns", c.turns}, {"clearance", c.clearance}, {"total", c.total}};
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

std::string default_output_dir(const ScenarioSpec& spec) {
  return "out/" + (spec.name.empty() ? std::string("scenario") : spec.name);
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
  j["planner"] = ev.planner;
  j["status"] = std::string(to_string(r.status));
  j["wall_ms"] = r.wall_ms;
  j["iterations"] = r.iterations;
  j["generations"] = r.generations;
  j["radius_used"] = r.radius_used;
  j["evaluations"] = r.evaluations;
  j["global_fallback"] = r.global_fallback;
  j["best_f_per_generation"] = r.best_f_per_generation;
  j["path"] = cells_json(has_path(r.status) ? r.path : Path{});
  j["cost"] = cost_json(r.cost);
  j["lattice"] = lattice_file.empty() ? nlohmann::json(nullptr) : nlohmann::json(lattice_file);
  return j;
}

nlohmann::json summary_json(const Simulation& sim, const std::string& version) {
  const Model& m = sim.model();
  const SimState& s = sim.state();
  const nlohmann::json effective = spec_to_json(m.spec);
  nlohmann::json j;
  j["version"] = version;
  j["scenario_file"] = m.spec.source_file;
  j["scenario"] = effective;
  j["scenario_sha256"] = sha256_hex(effective.dump());
  j["seed"] = m.spec.seed;
  j["planner"] = std::string(sim.planner().name());
  j["outcome"] = std::string(to_string(s.outcome));
  j["steps"] = s.step;
  j["sim_time_s"] = s.time_s;
  nlohmann::json list = nlohmann::json::array();
  for (const Collision& c : s.collisions) list.push_back({{"step", c.step}, {"obstacle", c.id}});
  j["collisions"] = {{"count", s.collisions.size()}, {"list", list}};
  j["danger_signals"] = s.danger_signals;
  j["replans"] = s.replans;
  j["executed"] = {{"distance", s.executed.distance},
                   {"turns", s.executed.turns},
                   {"clearance", s.executed.clearance},
                   {"F", s.executed.total},
                   {"cells", s.entered.size()}};
  const WallStats w = wall_stats(s.plan_wall_ms);
  j["planner_wall_ms"] = {{"total_ms", w.total_ms}, {"median_ms", w.median_ms}, {"p95_ms", w.p95_ms}, {"max_ms", w.max_ms}};
  j["events"] = sim.events().size();
  // Issue 10: every fallback, infeasible event and affinity evaluation is counted. The counts
  // come from the event log, so they agree with events.jsonl line by line.
  long fallbacks = 0, infeasible = 0, evaluations = 0;
  std::vector<long> per_event;
  for (const PlanEvent& ev : sim.events()) {
    fallbacks += ev.result.global_fallback ? 1 : 0;
    infeasible += ev.result.status == PlanStatus::Infeasible ? 1 : 0;
    evaluations += ev.result.evaluations;
    per_event.push_back(ev.result.evaluations);
  }
  std::sort(per_event.begin(), per_event.end());
  const std::size_t n = per_event.size();
  const double median = n == 0 ? 0.0 : n % 2 == 1 ? static_cast<double>(per_event[n / 2])
                                                  : 0.5 * static_cast<double>(per_event[n / 2 - 1] + per_event[n / 2]);
  j["fallbacks"] = fallbacks;
  j["infeasible_events"] = infeasible;
  j["evaluations"] = {{"total", evaluations}, {"median_per_event", median}};
  return j;
}

RunWriter::RunWriter(OutputOptions options) : opt_(std::move(options)) {
  tmp_dir_ = opt_.dir + ".tmp-" + std::to_string(::getpid());
  std::error_code ec;
  fs::remove_all(tmp_dir_, ec);
  fs::create_directories(tmp_dir_, ec);
  if (ec) throw OutputError("cannot create " + tmp_dir_ + ": " + ec.message());
  try {
    if (opt_.dump_lattice) fs::create_directories(tmp_dir_ + "/lattice", ec);
    if (!ec && opt_.frames != FramesMode::None) fs::create_directories(tmp_dir_ + "/frames", ec);
    if (ec) throw OutputError("cannot create a folder in " + tmp_dir_ + ": " + ec.message());
    events_ = open_or_throw(tmp_dir_ + "/events.jsonl");
    trajectory_ = open_or_throw(tmp_dir_ + "/trajectory.csv");
    write_line(trajectory_, "step,time_s,x_m,y_m,cell_x,cell_y", "trajectory.csv");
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
  const SimState& s = sim.state();
  char line[160];
  std::snprintf(line, sizeof line, "%ld,%.6f,%.6f,%.6f,%d,%d", s.step, s.time_s, s.robot_m.x(), s.robot_m.y(),
                s.robot_cell.x, s.robot_cell.y);
  write_line(trajectory_, line, "trajectory.csv");
  if (opt_.frames == FramesMode::Every) write_frame(sim.snapshot(), step_stem(s.step));
}

nlohmann::json RunWriter::finish(const Simulation& sim) {
  nlohmann::json summary = summary_json(sim, opt_.version);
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

  std::error_code ec;
  // With force, the old folder is moved aside first and removed only once the new one is in
  // place, so a failed rename leaves the old run where it was.
  std::string old_dir;
  if (fs::exists(opt_.dir, ec)) {
    if (!opt_.force) throw OutputError(opt_.dir + " exists (use --force to replace it)");
    old_dir = opt_.dir + ".old-" + std::to_string(::getpid());
    fs::remove_all(old_dir, ec);
    fs::rename(opt_.dir, old_dir, ec);
    if (ec) throw OutputError("cannot move " + opt_.dir + " aside to replace it: " + ec.message());
  }
  // Test seam (tests/app/output_errors_test.cc): with DMIASIM_TEST_FAIL_FINAL_RENAME set, this
  // rename fails as a refusing file system's would, so the put-back of the old run is tested.
  if (std::getenv("DMIASIM_TEST_FAIL_FINAL_RENAME") != nullptr) {
    ec = std::make_error_code(std::errc::permission_denied);
  } else {
    fs::rename(tmp_dir_, opt_.dir, ec);
  }
  if (ec) {
    const std::string why = ec.message();
    if (!old_dir.empty()) fs::rename(old_dir, opt_.dir, ec);
    throw OutputError("cannot rename " + tmp_dir_ + " to " + opt_.dir + ": " + why);
  }
  finished_ = true;
  if (!old_dir.empty()) fs::remove_all(old_dir, ec);
  return summary;
}

nlohmann::json run_and_write(Simulation& sim, const OutputOptions& options) {
  RunWriter writer(options);
  struct Detach {
    Simulation& sim;
    ~Detach() { sim.set_observer(nullptr); }
  } detach{sim};
  sim.set_observer(&writer);
  sim.run();
  return writer.finish(sim);
}

}  // namespace dmiasim
