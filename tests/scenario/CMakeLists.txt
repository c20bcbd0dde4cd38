dmiasim_test(scenario_loader_test SOURCES loader_test.cc overrides_test.cc limits_test.cc readme_test.cc
  DEPS dmiasim::scenario nlohmann_json::nlohmann_json)
