// (being written: the planner factory; see factory.h)
