dmiasim_module(sim SOURCES simulation.cc outputs.cc scenes.cc sha256.cc expect.cc
  DEPS Eigen3::Eigen dmiasim::physics dmiasim::planners dmiasim::scenario dmiasim::model dmiasim::lattice
       dmiasim::cost nlohmann_json::nlohmann_json)
