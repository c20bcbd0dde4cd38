# The pure pieces (SHA-256, expectation checks) are their own small library: no physics, no planner.
dmiasim_module(sim_checks SOURCES sha256.cc expect.cc DEPS Eigen3::Eigen nlohmann_json::nlohmann_json)
dmiasim_module(sim SOURCES simulation.cc outputs.cc scenes.cc
  DEPS dmiasim::sim_checks dmiasim::physics dmiasim::planners dmiasim::scenario dmiasim::model dmiasim::lattice
       dmiasim::cost nlohmann_json::nlohmann_json)
