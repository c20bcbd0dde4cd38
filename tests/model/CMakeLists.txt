# The polygon test builds Box2D shapes from the pieces to prove they are safe for b2PolygonShape::Set.
dmiasim_test(model_polygon_test SOURCES polygon_test.cc DEPS dmiasim::model_geometry box2d::box2d)
dmiasim_test(model_compile_test SOURCES model_test.cc DEPS dmiasim::model)
