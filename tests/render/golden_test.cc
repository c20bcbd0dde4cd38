// Golden images: a rendered frame against a stored PNG, with a per-pixel tolerance and a limit on
// the share of differing pixels (antialiased edges may move by a level between Mesa versions).
// Regenerate after an intended change: DMIASIM_UPDATE_GOLDEN=1 ctest -R RenderGolden
#include <gtest/gtest.h>

#include <string>

#include "render/image/compare.h"
#include "render/offscreen.h"
#include "render/samples/samples.h"

namespace dmiasim {
namespace {

std::string golden_path(const std::string& name) {
  return std::string(DMIASIM_SOURCE_DIR) + "/tests/render/golden/" + name + ".png";
}

TEST(RenderGolden, HandmadeFrame) {
  const samples::SampleFrame f = samples::handmade();
  OutputSpec out;
  out.pixels_per_cell = 20;
  const FrameSize size = frame_size(f.model, out);
  const auto backend = make_osmesa_backend();
  Image img;
  render_frame(f.model, f.snap, size, *backend, img);
  const GoldenResult r = compare_with_golden(img, golden_path("handmade"), /*tolerance=*/16,
                                             /*max_differing_percent=*/0.5);
  EXPECT_TRUE(r.ok) << r.message;
}

}  // namespace
}  // namespace dmiasim
