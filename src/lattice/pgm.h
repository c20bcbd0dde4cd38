// Binary PGM (P5) dumps of the lattice occupancy, for looking at a lattice with any image viewer.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dmiasim {

class Lattice;

/// The whole P5 file: header "P5\nW H\n255\n", then one byte per cell (0 free, 255 occupied),
/// the top row (y = H-1) first.
std::vector<std::uint8_t> pgm_bytes(const Lattice& lat);

/// Writes pgm_bytes(lat) to path + ".tmp", then renames it to path (readers never see a partial
/// file). Throws std::runtime_error naming the path and the errno text on failure.
void write_pgm(const Lattice& lat, const std::string& path);

}  // namespace dmiasim
