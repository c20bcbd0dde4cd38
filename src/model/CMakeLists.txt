# Polygon geometry is its own small library so the scenario loader can validate polygons.
dmiasim_module(model_geometry SOURCES polygon.cc DEPS dmiasim::core)
dmiasim_module(model SOURCES model.cc DEPS dmiasim::scenario dmiasim::model_geometry dmiasim::lattice)
