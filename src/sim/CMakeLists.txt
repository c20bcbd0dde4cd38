dmiasim_module(sim SOURCES simulation.cc outputs.cc expect.cc
  DEPS dmiasim::physics dmiasim::planners dmiasim::lattice dmiasim::cost nlohmann_json::nlohmann_json)
