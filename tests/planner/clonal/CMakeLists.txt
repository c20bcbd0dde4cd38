dmiasim_test(clonal_test SOURCES antibody_test.cc operators_test.cc dmia_test.cc dmia_repair_test.cc ais_test.cc ablation_test.cc
  DEPS dmiasim::planner_clonal dmiasim::planner_astar dmiasim::lattice dmiasim::cost dmiasim::core)
