// The OSMesa backend, checked by reading pixels at known places of a hand-made frame.
#include "render/gl/backend.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include "render/image/compare.h"
#include "render/offscreen.h"
#include "render/samples/samples.h"

namespace dmiasim {
namespace {

// The tiny sample (4 x 3 cells) at 400 x 322: 100 px cells, a 22 px strip.
constexpr FrameSize kSize{400, 322};

Rgba over(Rgba dst, Rgba src) {  // the backend's blend: src alpha over an opaque dst
  const auto mix = [&](std::uint8_t d, std::uint8_t s) {
    return static_cast<std::uint8_t>(std::lround((s * src.a + d * (255 - src.a)) / 255.0));
  };
  return {mix(dst.r, src.r), mix(dst.g, src.g), mix(dst.b, src.b), 255};
}

::testing::AssertionResult near(Rgba got, Rgba want, int tol) {
  const int d = std::max({std::abs(got.r - want.r), std::abs(got.g - want.g), std::abs(got.b - want.b)});
  if (d <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "got (" << int(got.r) << "," << int(got.g) << "," << int(got.b)
                                       << ") want (" << int(want.r) << "," << int(want.g) << ","
                                       << int(want.b) << ")";
}

class RenderBackendTest : public ::testing::TestWithParam<AntiAlias> {};

TEST_P(RenderBackendTest, PixelsAtKnownPlaces) {
  BackendOptions opt;
  opt.antialias = GetParam();
  const auto backend = make_osmesa_backend(opt);
  EXPECT_NE(backend->description().find("OpenGL"), std::string::npos) << backend->description();

  const samples::SampleFrame f = samples::tiny();
  Image img;
  render_frame(f.model, f.snap, kSize, *backend, img);
  ASSERT_EQ(img.width, 400);
  ASSERT_EQ(img.height, 322);
  ASSERT_EQ(img.channels, 4);
  const Palette pal;
  EXPECT_TRUE(near(img.at(50, 250), pal.static_cell, 1)) << "obstacle cell (0,0)";
  EXPECT_TRUE(near(img.at(250, 150), pal.path, 1)) << "path cell (2,1)";
  EXPECT_TRUE(near(img.at(150, 200), pal.path, 1)) << "path between (1,0) and (1,1)";
  EXPECT_TRUE(near(img.at(50, 50), pal.background, 1)) << "empty cell (0,2)";
  EXPECT_TRUE(near(img.at(350, 50), pal.background, 1)) << "empty cell (3,2)";
  EXPECT_TRUE(near(img.at(320, 120), pal.goal, 1)) << "goal cell (3,1), off the path";
  EXPECT_TRUE(near(img.at(150, 250), pal.robot, 1)) << "robot at the start";
  EXPECT_TRUE(near(img.at(120, 280), pal.start, 1)) << "start cell, outside the robot";
  const Rgba moving = body_colour(pal, MotionKind::Velocity);
  const Rgba body_fill{moving.r, moving.g, moving.b, pal.body_fill_alpha};
  EXPECT_TRUE(near(img.at(250, 50), over(over(pal.background, pal.moving_cell), body_fill), 2))
      << "a moving body's cell under its translucent outline";
  EXPECT_TRUE(near(img.at(399, 321), pal.strip, 1)) << "text strip";
  EXPECT_TRUE(near(img.at(100, 50), pal.grid, 1)) << "grid line between cells (0,2) and (1,2)";
}

TEST_P(RenderBackendTest, RendersTwiceTheSameAndResizes) {
  BackendOptions opt;
  opt.antialias = GetParam();
  const auto backend = make_osmesa_backend(opt);
  const samples::SampleFrame f = samples::handmade();
  Image a, b, c;
  render_frame(f.model, f.snap, {320, 262}, *backend, a);
  render_frame(f.model, f.snap, {160, 142}, *backend, c);
  render_frame(f.model, f.snap, {320, 262}, *backend, b);
  EXPECT_EQ(a.data, b.data);
  EXPECT_EQ(c.width, 160);
  EXPECT_EQ(c.height, 142);
}

INSTANTIATE_TEST_SUITE_P(AllAntialiasing, RenderBackendTest,
                         ::testing::Values(AntiAlias::None, AntiAlias::Msaa4, AntiAlias::Supersample2,
                                           AntiAlias::Feather),
                         [](const auto& p) {
                           switch (p.param) {
                             case AntiAlias::None: return std::string("None");
                             case AntiAlias::Msaa4: return std::string("Msaa4");
                             case AntiAlias::Supersample2: return std::string("Supersample2");
                             case AntiAlias::Feather: return std::string("Feather");
                           }
                           return std::string("unknown");
                         });

// The backend draws the static picture (grid, static map, the strip's background) once into a
// cached target and copies it into each frame, clipping the moving layers to the lattice rows.
// That must give the pixels of drawing every shape in order: also where a moving shape reaches
// into the strip, and after the static picture changed.
TEST_P(RenderBackendTest, CachedStaticPictureGivesThePixelsOfDrawingEverything) {
  BackendOptions opt;
  opt.antialias = GetParam();
  const samples::SampleFrame f = samples::handmade();
  const FrameSize size{320, 262};
  Scene cached = build_scene(f.model, f.snap, size);
  ASSERT_GT(cached.count(Layer::StaticCells), 0);
  ASSERT_EQ(cached.count(Layer::Strip), 1);
  const auto strip = std::find_if(cached.shapes.begin(), cached.shapes.end(),
                                  [](const Shape& sh) { return sh.layer == Layer::Strip; });
  const float top = strip->points[0].y;
  Shape across;  // a moving body over the strip's top edge
  across.kind = DrawKind::Circle;
  across.layer = Layer::Bodies;
  across.colour = {230, 100, 0, 200};
  across.points = {{160.0f, top - 3.0f}};
  across.radius_px = 12.0f;
  cached.shapes.insert(strip, across);
  // The same shapes behind a transparent first shape that is not static: nothing is cached.
  const auto uncached = [](Scene sc) {
    Shape none;
    none.kind = DrawKind::Polygon;
    none.layer = Layer::Background;
    none.colour = {0, 0, 0, 0};
    none.points = {{0.0f, 0.0f}, {1.0f, 0.0f}, {1.0f, 1.0f}};
    sc.shapes.insert(sc.shapes.begin(), none);
    return sc;
  };
  const auto draw = [&](RenderBackend& b, const Scene& sc) {
    Image img;
    b.begin(size);
    b.draw(sc);
    b.read(img);
    return img;
  };
  const auto backend = make_osmesa_backend(opt);
  const Image want = draw(*make_osmesa_backend(opt), uncached(cached));
  EXPECT_EQ(draw(*backend, cached).data, want.data) << "the frame that fills the cache";
  EXPECT_EQ(draw(*backend, cached).data, want.data) << "a frame from the cache";
  EXPECT_GT(compare_images(want, draw(*backend, uncached(build_scene(f.model, f.snap, size))), 0).differing, 0)
      << "the shape across the strip's edge is drawn";

  Scene changed = cached;  // a static map cell in another colour: the cache is redrawn
  for (Shape& sh : changed.shapes) {
    if (sh.layer == Layer::StaticCells && sh.kind == DrawKind::Polygon) {
      sh.colour = {200, 0, 200, 255};
      break;
    }
  }
  const Image want_changed = draw(*make_osmesa_backend(opt), uncached(changed));
  EXPECT_NE(want_changed.data, want.data);
  EXPECT_EQ(draw(*backend, changed).data, want_changed.data);

  Scene reaching = cached;  // an overlay shape over the strip's edge is drawn after the moving layers
  Shape mark = across;
  mark.layer = Layer::Overlay;
  mark.colour = {0, 0, 255, 255};
  mark.points = {{60.0f, top + 2.0f}};
  reaching.shapes.push_back(mark);
  const Image want_reaching = draw(*make_osmesa_backend(opt), uncached(reaching));
  EXPECT_NE(want_reaching.data, want.data);
  EXPECT_EQ(draw(*backend, reaching).data, want_reaching.data);
}

TEST(RenderBackend, AntialiasingSoftensEdges) {
  const samples::SampleFrame f = samples::tiny();
  const Palette pal;
  // Around the robot's rim: aliased pixels take one of the drawn colours; smoothed ones mix them.
  const auto mixed_pixels = [&](AntiAlias aa) {
    BackendOptions opt;
    opt.antialias = aa;
    Image img;
    render_frame(f.model, f.snap, kSize, *make_osmesa_backend(opt), img);
    int n = 0;
    for (int x = 100; x < 200; ++x)
      for (int y = 200; y < 300; ++y) {
        const Rgba p = img.at(x, y);
        n += (!near(p, pal.robot_edge, 2) && !near(p, pal.robot, 2) && !near(p, pal.start, 2) &&
              !near(p, pal.path, 2) && !near(p, pal.trail, 2) && !near(p, pal.grid, 2))
                 ? 1 : 0;
      }
    return n;
  };
  const int hard = mixed_pixels(AntiAlias::None);
  EXPECT_GT(mixed_pixels(AntiAlias::Msaa4), hard + 20);
  EXPECT_GT(mixed_pixels(AntiAlias::Supersample2), hard + 20);
  EXPECT_GT(mixed_pixels(AntiAlias::Feather), hard + 20);
}

TEST(RenderBackend, TwoContextsSideBySide) {
  const samples::SampleFrame f = samples::handmade();
  const auto one = make_osmesa_backend();
  const auto two = make_osmesa_backend();
  Image a, b;
  render_frame(f.model, f.snap, {320, 262}, *one, a);
  render_frame(f.model, f.snap, {320, 262}, *two, b);
  EXPECT_EQ(a.data, b.data);
  render_frame(f.model, f.snap, {320, 262}, *one, b);
  EXPECT_EQ(a.data, b.data);
}

TEST(RenderBackend, BadSizesThrowRenderError) {
  const auto backend = make_osmesa_backend();
  EXPECT_THROW(backend->begin({0, 10}), RenderError);
  EXPECT_THROW(backend->begin({100000, 10}), RenderError);
  backend->begin({64, 64});
  Scene s;
  s.width_px = 32;
  s.height_px = 32;
  EXPECT_THROW(backend->draw(s), RenderError);
}

TEST(RenderBackend, SingleThreadedLlvmpipeUnlessTheUserSaysOtherwise) {
  const auto backend = make_osmesa_backend();
  const char* v = std::getenv("LP_NUM_THREADS");
  ASSERT_NE(v, nullptr);
}

}  // namespace
}  // namespace dmiasim
