# The studies above the simulation: the compare engine (compare.*), its budget decorators
# (budget.*) and its report files (compare_report.*). They run simulations and read their
# outputs; nothing below includes them.
dmiasim_module(study SOURCES compare.cc budget.cc compare_report.cc
  DEPS dmiasim::sim dmiasim::sweep_core dmiasim::planners dmiasim::scenario dmiasim::model dmiasim::lattice
       dmiasim::cost nlohmann_json::nlohmann_json Threads::Threads)
