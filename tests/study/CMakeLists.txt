# Mirrors src/study (the compare engine's own tests are in tests/compare/): the statistics.
dmiasim_test(study_stats_test SOURCES stats_test.cc DEPS dmiasim::study)
dmiasim_test(study_paired_stats_test SOURCES paired_stats_test.cc DEPS dmiasim::study)
