dmiasim_test(core_test SOURCES rng_test.cc error_test.cc number_text_test.cc DEPS dmiasim::core)
# The polygon test builds Box2D shapes from the pieces to prove they are safe for b2PolygonShape::Set.
dmiasim_test(core_polygon_test SOURCES polygon_test.cc DEPS dmiasim::core box2d::box2d)
