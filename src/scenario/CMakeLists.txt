dmiasim_module(scenario SOURCES loader.cc movingai.cc gppc.cc rosmap.cc text_fields.cc
  DEPS dmiasim::core dmiasim::image dmiasim::cost nlohmann_json::nlohmann_json
  PRIVATE_DEPS yaml-cpp::yaml-cpp dmiasim::model_geometry)
