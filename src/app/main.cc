// dmiasim: the command line. Each subcommand lives in its own file and registers itself here.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "app/compare_command.h"
#include "app/report_command.h"
#include "app/run_command.h"
#include "app/sweep_command.h"
#include "core/error.h"
#include "planner/tables.h"
#if __has_include("app/scen_command.h")
#include "app/scen_command.h"
#define DMIASIM_HAVE_SCEN_COMMAND 1
#endif

#ifndef DMIASIM_VERSION
#define DMIASIM_VERSION "0.0.0"
#endif

namespace {

#ifdef DMIASIM_HAVE_SCEN_COMMAND
// `dmiasim scen FILE.scen [--map FILE.map] [--planner astar|dstar-lite|both]`: the work is in
// app/scen_command.cc.
void add_scen_command(CLI::App& app, std::function<int()>& action) {
  struct Args {
    std::string scen, map, planner;
  };
  auto args = std::make_shared<Args>();
  CLI::App* scen = app.add_subcommand(
      "scen",
      "Run every query of a MovingAI .scen file (version 1, or GPPC dynamic version 2 with its patches) with the "
      "exact planners and compare with the stored optima; exit 1 on a mismatch");
  scen->add_option("scen", args->scen, "MovingAI version-1 .scen file or GPPC version-2 .scen (its .patch beside it)")
      ->required();
  scen->add_option("--map", args->map, "Use this .map instead of the one a version-1 .scen names");
  scen->add_option("--planner", args->planner,
                   "astar (from scratch per query), dstar-lite (one instance, incremental across patches) or both "
                   "(default: astar on version 1, both on version 2)");
  scen->callback([args, &action] {
    action = [args] {
      return dmiasim::run_scen_command(args->scen, args->map, args->planner, std::cout, std::cerr);
    };
  });
}
#endif

// `dmiasim planners [--markdown [--table NAME]]`: what the planner registry holds, as the docs
// tables print it (scenarios/README.md, README.md hold copies a test keeps equal to this).
void add_planners_command(CLI::App& app, std::function<int()>& action) {
  struct Args {
    bool markdown = false;
    std::string table;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("planners", "List the planners, or print their docs tables from the registry");
  cmd->add_flag("--markdown", args->markdown, "Print the Markdown tables of the docs (all, or the one --table names)");
  std::string names;
  for (const std::string& n : dmiasim::planner_table_names()) names += (names.empty() ? "" : ", ") + n;
  cmd->add_option("--table", args->table, "With --markdown: one table (" + names + ")")
      ->check(CLI::IsMember(dmiasim::planner_table_names()));
  cmd->callback([args, &action] {
    action = [args] {
      if (!args->markdown) {
        if (!args->table.empty()) {
          std::cerr << "dmiasim planners: --table needs --markdown\n";
          return dmiasim::kExitBadInput;
        }
        std::cout << dmiasim::planner_list_text();
        return dmiasim::kExitOk;
      }
      bool first = true;
      for (const std::string& t : dmiasim::planner_table_names()) {
        if (!args->table.empty() && t != args->table) continue;
        if (!first) std::cout << "\n";
        if (args->table.empty()) std::cout << "<!-- planners:" << t << " -->\n";
        std::cout << dmiasim::planner_table_markdown(t);
        if (args->table.empty()) std::cout << "<!-- planners:end -->\n";
        first = false;
      }
      return dmiasim::kExitOk;
    };
  });
}

}  // namespace

namespace {

/// glibc gives each thread that allocates its own malloc arena, up to 8 per core, and each arena
/// reserves 64 MiB of address space: a sweep or compare with many workers under an address-space
/// limit (ulimit -v) then runs out of it long before it runs out of memory, and an allocation that
/// fails inside a destructor (nlohmann::json's frees its nested values through a vector) ends the
/// process. One arena per core keeps that reserve proportional to what can run at once. A user's
/// own setting (MALLOC_ARENA_MAX, or arena_max in GLIBC_TUNABLES) is left as it is.
void limit_malloc_arenas() {
#if defined(__GLIBC__)
  if (std::getenv("MALLOC_ARENA_MAX") != nullptr) return;
  if (const char* t = std::getenv("GLIBC_TUNABLES"); t != nullptr && std::strstr(t, "arena_max") != nullptr) return;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  mallopt(M_ARENA_MAX, static_cast<int>(std::min(cores, 64u)));
#endif
}

}  // namespace

int main(int argc, char** argv) {
  limit_malloc_arenas();
  CLI::App app{"dmiasim: a 2D robot path-planning simulator for the Danger Model Immune Algorithm (DMIA-PP)"};
  app.set_version_flag("--version", "dmiasim " DMIASIM_VERSION);
  app.require_subcommand(1);
  std::function<int()> action;

  // One registration per subcommand file; compare, sweep and report join here.
  dmiasim::add_run_command(app, action);
  dmiasim::add_compare_command(app, action);
  dmiasim::add_sweep_command(app, action);
  dmiasim::add_report_command(app, action);
#ifdef DMIASIM_HAVE_SCEN_COMMAND
  add_scen_command(app, action);
#endif
  add_planners_command(app, action);

  // An unknown first word is named (CLI11 would only say that a subcommand is required).
  if (argc > 1 && argv[1][0] != '-') {
    const std::string word = argv[1];
    bool known = false;
    std::string names;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
      known = known || sub->check_name(word);
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::string shown;
      for (char ch : word) shown += (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ? '?' : ch;
      std::cerr << "dmiasim: unknown subcommand '" << shown << "'; use one of: " << names << " (dmiasim --help)\n";
      return dmiasim::kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? dmiasim::kExitOk : dmiasim::kExitBadInput;
  }
  if (!action) {
    std::cerr << app.help();
    return dmiasim::kExitBadInput;
  }
  return action();
}
