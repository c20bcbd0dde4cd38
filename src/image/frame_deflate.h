// A deflate (RFC 1951) compressor made for rendered frames, inside a zlib stream (RFC 1950).
// A frame is mostly flat colour: a pixel repeats the one to its left, or a row repeats the row
// above. So matches are sought first at those two distances (one pixel back, one PNG row back),
// each extended 8 bytes at a time up to deflate's 258, and where neither is long, at the last
// place the next 4 bytes were seen (text glyphs, diagonal lines); everything else is a literal.
// One block with Huffman codes built for the frame (or stored blocks when those are smaller, e.g.
// noise). On the 800 x 876 benchmark frame 1.0 ms and 55 KB against libdeflate level 1's 3.8 ms
// and 90 KB (render/README.md, bench/render_bench.cc BM_EncodePng); any inflater reads it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace dmiasim::image {

/// Writes the zlib stream of `data[0, size)` to `out` from index `at` (growing `out` when it is
/// too small, never shrinking it) and returns its length. `row_bytes` is the length of one PNG
/// row (filter byte + pixels) and `pixel_bytes` the bytes per pixel (3 or 4): the two match
/// distances. Deterministic: the same input gives the same bytes.
std::size_t deflate_frame_rows(const std::uint8_t* data, std::size_t size, std::size_t row_bytes,
                               std::size_t pixel_bytes, std::vector<std::uint8_t>& out, std::size_t at);

}  // namespace dmiasim::image
