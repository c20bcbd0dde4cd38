// Netpbm maps: PGM (P5 binary, P2 plain) and, for colour maps, PPM (P6, P3).
#pragma once

#include <cstdint>
#include <string>

#include "image/raster.h"

namespace dmiasim::image {

/// True when `bytes` starts with a P2, P3, P5 or P6 magic number.
bool is_pnm(const std::uint8_t* bytes, std::size_t size);

/// Decodes a PGM or PPM: header "P5 W H maxval" (any whitespace, '#' comments to the end of a
/// line), one whitespace byte, then the samples (1 byte each when maxval < 256, else 2 bytes big
/// endian); P2/P3 write the samples as decimal text. maxval is 1 to 65535. Bytes after the last
/// binary sample are ignored (Netpbm allows several images in a file); extra plain samples are an
/// error. Errors are InputError: header and plain-text problems name `file:line:col`, problems in
/// binary samples name the byte offset ("at byte N", 0-based).
SampleImage decode_pnm(const std::uint8_t* bytes, std::size_t size, const std::string& file);

/// Reads a map image file, PNG or PGM/PPM by its first bytes (not its name). `shown` is how
/// errors name the file. Files over kMaxMapFileBytes, empty files and other formats are InputError.
SampleImage load_map_image(const std::string& path, const std::string& shown);

}  // namespace dmiasim::image
