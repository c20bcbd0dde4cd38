// The `output` section: frames and the lattice dump.
#include "scenario/load/internal.h"

namespace dmiasim::load {

void Loader::read_output(const YAML::Node& n, OutputSpec& o) {
  Fields f(r_, n, "output", {"frames", "frame_width_px", "pixels_per_cell", "dump_lattice"});
  if (auto v = f.get("frames")) o.frames = static_cast<FramesMode>(read_enum(r_, *v, "output.frames", kFramesNames, "frames mode"));
  if (auto v = f.get("frame_width_px")) o.frame_width_px = read_int32(r_, *v, "output.frame_width_px", 16, 16384);
  if (auto v = f.get("pixels_per_cell")) o.pixels_per_cell = read_int32(r_, *v, "output.pixels_per_cell", 0, 256);
  if (auto v = f.get("dump_lattice")) o.dump_lattice = read_bool(r_, *v, "output.dump_lattice");
}

}  // namespace dmiasim::load
