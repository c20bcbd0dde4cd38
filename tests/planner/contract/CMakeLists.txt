# The planner contract, one test over every registered planner name (built-in and registered alike).
dmiasim_test(planner_contract_test SOURCES contract_test.cc DEPS dmiasim::planners dmiasim::model dmiasim::scenario)
