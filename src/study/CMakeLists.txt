# The studies above the simulation: the compare engine (compare.*), its budget decorators
# (budget.*), its report files (compare_report.*) and the statistics every study table prints
# (stats.*, paired_stats.*). They run simulations and read their outputs; nothing below includes
# them, and sweep (above) uses the statistics and compare's writers.
dmiasim_module(study SOURCES compare.cc budget.cc compare_report.cc stats.cc paired_stats.cc
  DEPS dmiasim::sim dmiasim::planners dmiasim::scenario dmiasim::model dmiasim::lattice
       dmiasim::cost nlohmann_json::nlohmann_json Threads::Threads)
