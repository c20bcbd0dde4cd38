#include "render/image/compare.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "render/image/png.h"
#include "render/render_error.h"

namespace dmiasim {

ImageDiff compare_images(const Image& a, const Image& b, int tolerance) {
  ImageDiff d;
  d.same_size = a.width == b.width && a.height == b.height;
  if (!d.same_size) return d;
  d.total = static_cast<long>(a.width) * a.height;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      const Rgba p = a.at(x, y), q = b.at(x, y);
      const int delta = std::max({std::abs(p.r - q.r), std::abs(p.g - q.g), std::abs(p.b - q.b)});
      d.max_channel_delta = std::max(d.max_channel_delta, delta);
      if (delta > tolerance) ++d.differing;
    }
  }
  return d;
}

GoldenResult compare_with_golden(const Image& actual, const std::string& golden_path, int tolerance,
                                 double max_differing_percent) {
  GoldenResult r;
  const char* update = std::getenv("DMIASIM_UPDATE_GOLDEN");
  if (update != nullptr && std::strcmp(update, "1") == 0) {
    write_png_file(actual, golden_path, PngColour::Rgb);
    r.ok = true;
    r.message = "golden image written: " + golden_path;
    return r;
  }
  if (!std::filesystem::exists(golden_path)) {
    r.golden_missing = true;
    r.message = "golden image missing: " + golden_path + " (run with DMIASIM_UPDATE_GOLDEN=1 to create it)";
    return r;
  }
  Image golden;
  try {
    golden = read_png_file(golden_path);
  } catch (const RenderError& e) {
    r.message = e.what();
    return r;
  }
  r.diff = compare_images(actual, golden, tolerance);
  char buf[512];
  if (!r.diff.same_size) {
    std::snprintf(buf, sizeof buf, "size %dx%d differs from golden %dx%d (%s)", actual.width,
                  actual.height, golden.width, golden.height, golden_path.c_str());
  } else {
    r.ok = r.diff.differing_percent() <= max_differing_percent;
    std::snprintf(buf, sizeof buf,
                  "%ld of %ld pixels (%.3f%%) differ by more than %d (limit %.3f%%), max delta %d (%s)",
                  r.diff.differing, r.diff.total, r.diff.differing_percent(), tolerance,
                  max_differing_percent, r.diff.max_channel_delta, golden_path.c_str());
  }
  r.message = buf;
  return r;
}

}  // namespace dmiasim
