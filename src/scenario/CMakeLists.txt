# The loader is split by section (src/scenario/load/*.cc, private header load/internal.h); those
# files are the only ones that include yaml-cpp. The obstacle kinds are one file each in kinds/:
# a new kind is a new file there and one line in obstacle_kind.cc.
file(GLOB _kind_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kinds/*.cc)
dmiasim_module(scenario SOURCES
  load/reader.cc load/top.cc load/cost.cc load/map.cc load/ros_yaml.cc load/obstacles.cc load/robot.cc
  load/planner.cc load/output.cc load/expect.cc load/overrides.cc load/spec_json.cc
  movingai.cc gppc.cc rosmap.cc text_fields.cc obstacle_kind.cc ${_kind_sources}
  DEPS dmiasim::core dmiasim::image dmiasim::cost nlohmann_json::nlohmann_json
  PRIVATE_DEPS yaml-cpp::yaml-cpp)
