// Hostile inputs through the real binary (forked, tests/app/subprocess.h): values past
// float range given by --set, names that would become paths or terminal escapes, output folders
// that must never be removed, integer options that must not wrap, readers given devices and
// FIFOs, nan expected costs, JSON nested 60,000 deep, resumes after an input file changed, and
// sweeps whose planner ignores a swept key. The file cases (scenario keys, map files) are in the
// corpus, tests/invalid.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "../sanitizer.h"
#include "subprocess.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
namespace sp = testing_subprocess;

constexpr const char* kSmall = R"(name: small
lattice: {width: 8, height: 8}
dt_s: 0.1
max_steps: 100
robot: {start: [0, 0], goal: [7, 7]}
obstacles:
  - {id: box, type: static, shape: {box: [1, 1]}, pose: {position_m: [4.5, 2.5]}}
planner: {algorithm: astar}
)";

class Hardening : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dmiasim_hardening_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "work");
    write("work/small.yaml", kSmall);
  }
  void TearDown() override { fs::remove_all(dir_); }

  void write(const std::string& rel, const std::string& text) {
    fs::create_directories((dir_ / rel).parent_path());
    std::ofstream(dir_ / rel, std::ios::binary) << text;
  }
  /// Runs the binary with the working folder dir_/work.
  sp::Result run(const std::vector<std::string>& args) { return sp::run(args, dir_, (dir_ / "work").string()); }

  fs::path dir_;
};

// ---- Class 1: --set values go through the same ranges as the file's own keys. ----------------

TEST_F(Hardening, SetValuesPastFloatRangeAreRefusedAtLoad) {
  for (const std::string set : {"obstacles[0].pose.position_m=[1e39, 4]", "lattice.cell_m=1e39", "lattice.cell_m=1e-300",
                                "dt_s=5e-324", "cost.w_distance=1e308", "obstacles[0].shape={box: [1e39, 1]}",
                                "robot.speed_mps=1e39", "obstacles[0].pose.angle_deg=1e39"}) {
    const sp::Result r = run({"run", "small.yaml", "--set", set, "--out", "o"});
    EXPECT_EQ(r.code, 2) << set << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("--set: ", 0), 0u) << set << "\n" << r.err;
    EXPECT_NE(r.err.find("allowed: "), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "work" / "o")) << set;
  }
}

TEST_F(Hardening, YamlTagsInSetValuesAreRefused) {
  const sp::Result r = run({"run", "small.yaml", "--set", "max_steps=!!str 100", "--out", "o"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("YAML tags are not supported (got !!str)"), std::string::npos) << r.err;
}

// ---- Class 2: names and output folders. -------------------------------------------------------

TEST_F(Hardening, ANameWithDotsAndSlashesStaysInsideOut) {
  fs::create_directories(dir_ / "victim");
  write("victim/keep.txt", "mine");
  for (const bool force : {false, true}) {
    std::vector<std::string> args = {"run", "small.yaml", "--set", "name=../../victim", "-q"};
    if (force) args.push_back("--force");
    const sp::Result r = run(args);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(dir_ / "victim" / "keep.txt"));
    EXPECT_FALSE(fs::exists(dir_ / "victim" / "summary.json"));
    EXPECT_TRUE(fs::exists(dir_ / "work" / "out" / "_._.._victim" / "summary.json"));
    if (!force) {
      // A second run without --force refuses the existing folder, as for any name.
      EXPECT_EQ(run(args).code, 2);
    }
  }
}

TEST_F(Hardening, CompareDefaultFolderIsASlugToo) {
  fs::create_directories(dir_ / "victim");
  const sp::Result r =
      run({"compare", "small.yaml", "--planners", "astar", "--seeds", "1", "--set", "name=../../victim", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_empty(dir_ / "victim"));
  EXPECT_TRUE(fs::exists(dir_ / "work" / "out" / "compare-_._.._victim" / "compare.json"));
}

TEST_F(Hardening, NamesArePrintedWithoutControlOrBidiCharacters) {
  const sp::Result r = run({"run", "small.yaml", "--set", "name=\"\\e[31mred\\u202Eevil\\n\"", "--out", "o"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("\xE2\x80\xAE"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.rfind("\\x1b[31mred\\u{202E}evil\\x0a: reached", 0), 0u) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
}

TEST_F(Hardening, LongNamesWorkDespiteTheTemporarySuffix) {
  for (std::size_t n : {247u, 250u, 255u}) {
    const std::string name(n, 'n');
    const sp::Result by_name = run({"run", "small.yaml", "--set", "name=" + name, "-q", "--force"});
    EXPECT_EQ(by_name.code, 0) << n << ": " << by_name.err;
    const sp::Result by_out = run({"run", "small.yaml", "--out", name, "-q"});
    EXPECT_EQ(by_out.code, 0) << n << ": " << by_out.err;
    EXPECT_TRUE(fs::exists(dir_ / "work" / name / "summary.json")) << n;
    fs::remove_all(dir_ / "work" / name);
  }
}

TEST_F(Hardening, ForceNeverReplacesAFile) {
  write("work/result.txt", "precious");
  for (const std::string out : {"result.txt", "small.yaml"}) {
    const sp::Result r = run({"run", "small.yaml", "--out", out, "--force"});
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("is not a folder; it is never replaced"), std::string::npos) << r.err;
  }
  EXPECT_EQ(sp::read_all((dir_ / "work" / "result.txt").string()), "precious");
  EXPECT_EQ(sp::read_all((dir_ / "work" / "small.yaml").string()), kSmall);
  const sp::Result c = run({"compare", "small.yaml", "--planners", "astar", "--seeds", "1", "--out", "result.txt", "--force"});
  EXPECT_EQ(c.code, 2) << c.err;
  EXPECT_EQ(sp::read_all((dir_ / "work" / "result.txt").string()), "precious");
}

TEST_F(Hardening, ForceReplacesOnlyAnEarlierOutput) {
  fs::create_directories(dir_ / "work" / "src");
  write("work/src/main.cc", "int main() {}");
  const sp::Result r = run({"run", "small.yaml", "--out", "src", "--force"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("holds no earlier output (no summary.json)"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "work" / "src" / "main.cc"));
  // An earlier run's folder is replaced.
  ASSERT_EQ(run({"run", "small.yaml", "--out", "res", "-q"}).code, 0);
  EXPECT_EQ(run({"run", "small.yaml", "--out", "res", "--force", "-q"}).code, 0);
  for (const std::string dot : {".", "..", "/"}) EXPECT_EQ(run({"run", "small.yaml", "--out", dot, "--force"}).code, 2) << dot;
}

TEST_F(Hardening, TrailingSlashNamesTheFolder) {
  const sp::Result r = run({"run", "small.yaml", "--out", "res/", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "work" / "res" / "summary.json"));
  for (const auto& e : fs::directory_iterator(dir_ / "work")) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
  EXPECT_EQ(run({"run", "small.yaml", "--out", "res//", "--force", "-q"}).code, 0);
  const sp::Result again = run({"run", "small.yaml", "--out", "res/"});
  EXPECT_EQ(again.code, 2) << again.err;  // exists, no --force: refused before the run
}

TEST_F(Hardening, StaleTemporaryFoldersAreLeftAlone) {
  // A leftover DIR.tmp-<pid> or DIR.old-<pid> (a crashed run whose pid is reused) is not ours to
  // delete; the run takes another name. The child's pid is not known in advance: the next pids
  // after ours are taken (children get increasing pids unless the counter wraps).
  const int me = static_cast<int>(::getpid());
  for (int pid = me; pid < me + 300; ++pid) {
    for (const char* kind : {".tmp-", ".old-"}) {
      fs::create_directories(dir_ / "work" / ("res" + std::string(kind) + std::to_string(pid)));
      std::ofstream(dir_ / "work" / ("res" + std::string(kind) + std::to_string(pid)) / "mine") << "x";
    }
  }
  ASSERT_EQ(run({"run", "small.yaml", "--out", "res", "-q"}).code, 0);
  ASSERT_EQ(run({"run", "small.yaml", "--out", "res", "--force", "-q"}).code, 0);
  for (int pid = me; pid < me + 300; ++pid) {
    for (const char* kind : {".tmp-", ".old-"}) {
      EXPECT_TRUE(fs::exists(dir_ / "work" / ("res" + std::string(kind) + std::to_string(pid)) / "mine")) << pid;
    }
  }
  EXPECT_TRUE(fs::exists(dir_ / "work" / "res" / "summary.json"));
}

// ---- Class 6: integer options do not wrap; unknown subcommands are named. ---------------------

TEST_F(Hardening, NegativeIntegerOptionsAreRefused) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"run", "small.yaml", "--seed", "-1"}, {"run", "small.yaml", "--seed", "18446744073709551616"},
        {"run", "small.yaml", "--max-steps", "-5"}, {"run", "small.yaml", "--frame-width", "-64"},
        {"run", "small.yaml", "--seed", "1e3"}, {"sweep", "small.yaml", "--out", "s", "-j", "-1"},
        {"sweep", "small.yaml", "--out", "s", "-j", "0"}}) {
    const sp::Result r = run(args);
    EXPECT_EQ(r.code, 2) << args[2] << " " << args.back() << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "work" / "out")) << args.back();
    EXPECT_FALSE(fs::exists(dir_ / "work" / "s")) << args.back();
  }
}

TEST_F(Hardening, UnknownSubcommandIsNamed) {
  const sp::Result r = run({"frobnicate", "small.yaml"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown subcommand 'frobnicate'; use one of: run, compare, sweep, report"), std::string::npos)
      << r.err;
}

TEST_F(Hardening, MessagesAgreeInNumber) {
  const sp::Result r = run({"run", "small.yaml", "--out", "o", "--check"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find("1 replans"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("1 collisions"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" 0 collisions"), std::string::npos) << r.out;
}

// ---- Class 4 and 6: readers. -------------------------------------------------------------------

TEST_F(Hardening, ScenRefusesDevicesAndFifos) {
  const fs::path fifo = dir_ / "work" / "pipe.scen";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& path : {std::string("/dev/zero"), fifo.string()}) {
    const sp::Result r = run({"scen", path});
    EXPECT_EQ(r.code, 2) << path << "\n" << r.err;
    EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
  }
  const sp::Result m = run({"run", "small.yaml", "--set", "map={file: /dev/zero}", "--out", "o"});
  EXPECT_EQ(m.code, 2) << m.err;
}

TEST_F(Hardening, ScenRefusesAPatchFileThatIsAFifoOrADevice) {
  // GPPC version 2: the .scen names its patch file; a FIFO there would block the reader forever
  // and a device would be read until memory runs out.
  const fs::path fifo = dir_ / "work" / "pipe.patch";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& patch : {fifo.string(), std::string("/dev/zero")}) {
    write("work/p.scen", "version 2\nheight 3\nwidth 3\ncost 1 octile\npatch " + patch + "\ncommands\nQ 0 0 0 2 2 2.82842712\n");
    const sp::Result r = run({"scen", "p.scen"});
    EXPECT_EQ(r.code, 2) << patch << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "") << patch;
  }
  // Version 1: the map a query names, the same way.
  const fs::path map_fifo = dir_ / "work" / "pipe.map";
  ASSERT_EQ(::mkfifo(map_fifo.c_str(), 0600), 0);
  write("work/m.scen", "version 1\n0\tpipe.map\t3\t3\t0\t0\t2\t2\t2.82842712\n");
  const sp::Result r = run({"scen", "m.scen"});
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("m.scen:2: map file pipe.map is not a regular file"), std::string::npos) << r.err;
}

TEST_F(Hardening, ScenExpectedCostNanOrInfIsAnError) {
  write("work/m.map", "type octile\nheight 3\nwidth 3\nmap\n...\n...\n...\n");
  for (const std::string cost : {"nan", "inf", "-inf", "NaN", "infinity"}) {
    write("work/q.scen", "version 1\n0\tm.map\t3\t3\t0\t0\t2\t2\t" + cost + "\n");
    const sp::Result r = run({"scen", "q.scen"});
    EXPECT_EQ(r.code, 2) << cost << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find("is not a number"), std::string::npos) << r.err;
    // GPPC version 2: the same rule.
    write("work/q2.patch", "");
    write("work/q2.scen", "version 2\nheight 3\nwidth 3\ncost 1 octile\npatch q2.patch\ncommands\nQ 0 0 0 2 2 " + cost + "\n");
    const sp::Result v2 = run({"scen", "q2.scen"});
    EXPECT_EQ(v2.code, 2) << cost << "\n" << v2.out << v2.err;
    EXPECT_NE(v2.err.find("q2.scen:7:13: cost '" + cost + "' is not a number"), std::string::npos) << v2.err;
  }
}

TEST_F(Hardening, ScenRefusesAnEmptyFile) {
  write("work/empty.scen", "");
  const sp::Result r = run({"scen", "empty.scen"});
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("empty.scen:1:1: no 'version' line"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("0 queries"), std::string::npos) << r.out;
}

TEST_F(Hardening, ReportSurvivesDeeplyNestedJson) {
  fs::create_directories(dir_ / "work" / "deep");
  write("work/deep/results.jsonl", std::string(60000, '[') + std::string(60000, ']') + "\n");
  const sp::Result r = run({"report", "deep"});
  EXPECT_EQ(r.code, 2) << r.err;  // no result lines at all
  EXPECT_NE(r.err.find("results.jsonl:1: not a result line"), std::string::npos) << r.err;
}

TEST_F(Hardening, ReportRefusesTheSameRunIdFromDifferentScenarios) {
  write("work/other.yaml", std::string(kSmall).replace(std::string(kSmall).find("max_steps: 100"), 14, "max_steps: 90"));
  ASSERT_EQ(run({"sweep", "small.yaml", "--out", "a", "--seeds", "1", "-q"}).code, 0);
  ASSERT_EQ(run({"sweep", "other.yaml", "--out", "b", "--seeds", "1", "-q"}).code, 0);
  const sp::Result r = run({"report", "a", "b"});
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("but of a different scenario"), std::string::npos) << r.err;
  // The same folder twice is a real duplicate.
  const sp::Result same = run({"report", "a", "a"});
  EXPECT_EQ(same.code, 0) << same.err;
  EXPECT_NE(same.out.find("(1 duplicate run id dropped)"), std::string::npos) << same.out;
}

// ---- Sweeps. -----------------------------------------------------------------------------------

TEST_F(Hardening, SweepResumeNoticesAChangedMapFile) {
  write("work/m.map", "type octile\nheight 4\nwidth 4\nmap\n....\n....\n....\n....\n");
  write("work/map.yaml", "map: {file: m.map}\nrobot: {start: [0, 0], goal: [3, 3]}\nplanner: {algorithm: astar}\n");
  ASSERT_EQ(run({"sweep", "map.yaml", "--out", "s", "--seeds", "1-2", "-q"}).code, 0);
  ASSERT_EQ(run({"sweep", "map.yaml", "--out", "s", "--seeds", "1-3", "-q"}).code, 0);  // same inputs: resumes
  write("work/m.map", "type octile\nheight 4\nwidth 4\nmap\n....\n.@@.\n....\n....\n");
  const sp::Result r = run({"sweep", "map.yaml", "--out", "s", "--seeds", "1-3", "-q"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("holds results made from other input files"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("m.map"), std::string::npos) << r.err;
}

TEST_F(Hardening, SweepDoesNotRepeatRunsWhosePlannerIgnoresAKey) {
  const sp::Result r = run({"sweep", "small.yaml", "--out", "s", "--seeds", "1", "--set", "planner.algorithm=dmia,ais,astar",
                            "--set", "planner.dmia.clones=10,20,30", "--set", "max_steps=100,101"});
  ASSERT_EQ(r.code, 0) << r.err;
  // dmia: 3 clone counts x 2 max_steps; ais and astar: 2 max_steps each, clones not applying.
  std::ifstream in(dir_ / "work" / "s" / "results.jsonl");
  std::size_t lines = 0, with_radius = 0;
  for (std::string l; std::getline(in, l);) {
    ++lines;
    const nlohmann::json j = nlohmann::json::parse(l);
    const bool has = j["params"].contains("planner.dmia.clones");
    with_radius += has ? 1 : 0;
    EXPECT_EQ(has, j["params"]["planner.algorithm"] == "dmia") << l;
  }
  EXPECT_EQ(lines, 10u);
  EXPECT_EQ(with_radius, 6u);
  EXPECT_NE(r.err.find("sweep: 10 runs (8 duplicates not run"), std::string::npos) << r.err;
  // danger_radius sets ais's reach too: it is swept for ais, not for astar.
  const sp::Result r2 = run({"sweep", "small.yaml", "--out", "s2", "--seeds", "1", "--set", "planner.algorithm=ais,astar",
                             "--set", "planner.dmia.danger_radius=2,3"});
  ASSERT_EQ(r2.code, 0) << r2.err;
  EXPECT_NE(r2.err.find("sweep: 3 runs (1 duplicate not run"), std::string::npos) << r2.err;
  // splice_radius is read by the hybrid alone: swept for dmia-repair, not for dmia.
  const sp::Result r3 = run({"sweep", "small.yaml", "--out", "s3", "--seeds", "1", "--set",
                             "planner.algorithm=dmia,dmia-repair", "--set", "planner.dmia.splice_radius=auto,8"});
  ASSERT_EQ(r3.code, 0) << r3.err;
  EXPECT_NE(r3.err.find("sweep: 3 runs (1 duplicate not run"), std::string::npos) << r3.err;
}

// The binary with `args` in dir_/work under a 300 MB address-space limit, which holds a few
// 8 MB thread stacks, not 200: pthread_create fails. Returns the exit code and stderr.
std::pair<int, std::string> run_with_little_address_space(const fs::path& dir, std::vector<std::string> args) {
  const std::string out = (dir / "stdout").string(), errf = (dir / "stderr").string();
  args.insert(args.begin(), DMIASIM_BINARY);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir((dir / "work").c_str()) != 0) ::_exit(126);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(errf.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0 || ::dup2(o, 1) < 0 || ::dup2(e, 2) < 0) ::_exit(126);
    rlimit rl{};
    rl.rlim_cur = rl.rlim_max = 300u << 20;
    if (::setrlimit(RLIMIT_AS, &rl) != 0) ::_exit(126);
    ::execv(DMIASIM_BINARY, argv.data());
    ::_exit(127);
  }
  const int code = sp::wait_exit(pid);
  return {code, sp::read_all(errf)};
}

TEST_F(Hardening, SweepGoesOnWhenWorkerThreadsCannotBeCreated) {
#ifdef DMIASIM_UNDER_ASAN
  GTEST_SKIP() << "needs an address-space limit, which AddressSanitizer's shadow memory cannot run under";
#endif
  const auto [code, err] =
      run_with_little_address_space(dir_, {"sweep", "small.yaml", "--out", "s", "--seeds", "1-50", "-j", "200"});
  // Not "terminate called without an active exception" (134). The threads that exist may use
  // up the little address space left, so a run can fail with bad_alloc (exit 3, counted).
  EXPECT_TRUE(code == 0 || code == 3) << code << "\n" << err;
  EXPECT_NE(err.find("worker threads (Resource temporarily unavailable); going on with"), std::string::npos) << err;
  std::ifstream in(dir_ / "work" / "s" / "results.jsonl");
  std::size_t lines = 0;
  for (std::string l; std::getline(in, l);) ++lines;
  EXPECT_GT(lines, 0u);
  EXPECT_NE(err.find("sweep: 50/50 runs done"), std::string::npos) << err;  // every run was tried
}

TEST_F(Hardening, CompareGoesOnWhenWorkerThreadsCannotBeCreated) {
#ifdef DMIASIM_UNDER_ASAN
  GTEST_SKIP() << "needs an address-space limit, which AddressSanitizer's shadow memory cannot run under";
#endif
  const auto [code, err] = run_with_little_address_space(
      dir_,
      {"compare", "small.yaml", "--planners", "astar,dstar-lite", "--out", "c", "--seeds", "1-60", "-j", "200", "-q"});
  // Not std::terminate (a joinable thread destroyed while the exception of a refused one leaves).
  // The threads that exist may use up the address space left: then a run fails with bad_alloc.
  EXPECT_TRUE(code == 0 || code == 3) << code << "\n" << err;
  if (code == 0) {
    EXPECT_TRUE(fs::exists(dir_ / "work" / "c" / "compare.json"));
  }
}

TEST_F(Hardening, AMillionCombinationsStartAtOnceAndStopOnASignal) {
  std::string a = "max_steps=", b = "cost.w_turn=";
  for (int i = 0; i < 1000; ++i) {
    if (i > 0) {
      a += ',';
      b += ',';
    }
    a += std::to_string(100 + i);  // appended: GCC 12 -Wrestrict false positive on "," + str
    b += std::to_string(i);
  }
  sp::ChildOptions o;
  o.cwd = (dir_ / "work").string();
  o.stdout_file = (dir_ / "stdout").string();
  o.stderr_file = (dir_ / "stderr").string();
  const pid_t pid = sp::spawn({"sweep", "small.yaml", "--out", "s", "--set", a, "--set", b, "-j", "1"}, o);
  // Runs are written within seconds (the combinations are not all validated first) ...
  const bool started = sp::wait_until(
      [&] {
        std::error_code ec;
        return fs::file_size(dir_ / "work" / "s" / "results.jsonl", ec) > 0 && !ec;
      },
      60.0);
  EXPECT_TRUE(started) << sp::read_all(o.stderr_file);
  ::kill(pid, SIGTERM);
  // ... and SIGTERM ends the sweep (the safety net kills a hung child so the test fails, not hangs).
  bool exited = false;
  int code = -1;
  const bool ended = sp::wait_until(
      [&] {
        int status = 0;
        if (::waitpid(pid, &status, WNOHANG) != pid) return false;
        exited = true;
        code = WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
        return true;
      },
      30.0);
  if (!ended) {
    ::kill(pid, SIGKILL);
    sp::wait_exit(pid);
  }
  EXPECT_TRUE(exited);
  EXPECT_EQ(code, 143) << sp::read_all(o.stderr_file);
  EXPECT_NE(sp::read_all(o.stderr_file).find("interrupted by SIGTERM"), std::string::npos);
}

}  // namespace
}  // namespace dmiasim
