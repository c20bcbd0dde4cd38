dmiasim_test(scenario_loader_test SOURCES loader_test.cc overrides_test.cc limits_test.cc readme_test.cc
  DEPS dmiasim::scenario dmiasim::planners nlohmann_json::nlohmann_json)
# GPPC dynamic track parsers and `dmiasim scen` on version-2 files; scen_command.cc is linked in directly.
dmiasim_test(scenario_gppc_test SOURCES gppc_test.cc ${PROJECT_SOURCE_DIR}/src/app/scen_command.cc
  DEPS dmiasim::scenario dmiasim::planners dmiasim::lattice)
# ROS map_server maps and occupancy images as scenario maps.
dmiasim_test(scenario_rosmap_test SOURCES rosmap_test.cc
  DEPS dmiasim::scenario dmiasim::planners dmiasim::image nlohmann_json::nlohmann_json)
# nav2's depot and warehouse maps through the real binary (skipped when the maps are absent).
if(TARGET dmiasim)
  dmiasim_test(scenario_real_maps_test SOURCES real_maps_test.cc DEPS dmiasim::scenario nlohmann_json::nlohmann_json)
  target_include_directories(scenario_real_maps_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/app)
  target_compile_definitions(scenario_real_maps_test PRIVATE DMIASIM_BINARY="$<TARGET_FILE:dmiasim>")
  add_dependencies(scenario_real_maps_test dmiasim)
endif()
# An obstacle kind registered from its test file alone, through the loader, model, physics, the
# loop's lattice cells and the frame's scene.
if(TARGET dmiasim_sim AND TARGET dmiasim_render_scene)
  dmiasim_test(scenario_obstacle_kind_test SOURCES obstacle_kind_test.cc
    DEPS dmiasim::sim dmiasim::render_scene dmiasim::scenario dmiasim::planners nlohmann_json::nlohmann_json)
endif()
