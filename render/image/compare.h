// Golden-image comparison: how many pixels differ by more than a per-channel tolerance.
#pragma once

#include <string>

#include "render/image/image.h"

namespace dmiasim {

struct ImageDiff {
  bool same_size = false;
  long differing = 0;          ///< pixels with some channel off by more than the tolerance
  long total = 0;              ///< pixels compared
  int max_channel_delta = 0;   ///< the largest channel difference seen
  double differing_percent() const { return total > 0 ? 100.0 * static_cast<double>(differing) / static_cast<double>(total) : 0.0; }
};

/// Compares RGB (alpha ignored) of two images of any row order and channel count.
ImageDiff compare_images(const Image& a, const Image& b, int tolerance);

struct GoldenResult {
  bool ok = false;
  bool golden_missing = false;
  ImageDiff diff;
  std::string message;  ///< human-readable, for test failures
};

/// Compares `actual` with the golden PNG at `golden_path`: ok when the sizes match and at most
/// max_differing_percent of the pixels differ by more than `tolerance` in some channel. When the
/// environment variable DMIASIM_UPDATE_GOLDEN=1 is set, (re)writes the golden file and reports ok.
GoldenResult compare_with_golden(const Image& actual, const std::string& golden_path, int tolerance,
                                 double max_differing_percent);

}  // namespace dmiasim
