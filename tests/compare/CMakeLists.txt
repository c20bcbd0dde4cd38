dmiasim_test(compare_test SOURCES compare_test.cc DEPS dmiasim::sim nlohmann_json::nlohmann_json)
