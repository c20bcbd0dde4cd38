dmiasim_test(compare_test SOURCES compare_test.cc DEPS dmiasim::sim nlohmann_json::nlohmann_json)
# `dmiasim compare` through run_compare_command(); compare_command.cc is linked in directly (no main()).
dmiasim_test(app_compare_test SOURCES compare_command_test.cc ${PROJECT_SOURCE_DIR}/src/app/compare_command.cc
  DEPS dmiasim::sim dmiasim::scenario CLI11::CLI11 nlohmann_json::nlohmann_json)
