// dmiasim: the command line. Each subcommand lives in its own file and registers itself here.
#include <CLI/CLI.hpp>

#include <functional>
#include <iostream>

#include "app/run_command.h"
#include "core/error.h"
#if __has_include("app/scen_command.h")
#include "app/scen_command.h"
#define DMIASIM_HAVE_SCEN_COMMAND 1
#endif

#ifndef DMIASIM_VERSION
#define DMIASIM_VERSION "0.0.0"
#endif

int main(int argc, char** argv) {
  CLI::App app{"dmiasim: a 2D robot path-planning simulator for the Danger Model Immune Algorithm (DMIA-PP)"};
  app.set_version_flag("--version", "dmiasim " DMIASIM_VERSION);
  app.require_subcommand(1);
  std::function<int()> action;

  // One registration per subcommand file; compare, sweep and report join here.
  dmiasim::add_run_command(app, action);
#ifdef DMIASIM_HAVE_SCEN_COMMAND
  dmiasim::add_scen_command(app, action);
#endif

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
