# The bad-input corpus: every NN-name.yaml here must fail to load with exactly the first line
# of NN-name.expected (or load cleanly when that file says OK).
dmiasim_test(invalid_corpus_test SOURCES invalid_corpus_test.cc DEPS dmiasim::scenario dmiasim::planners)
