// libFuzzer target: occupancy images (PGM/PPM and PNG maps) -> the image decoders -> the ROS
// map_server pixel rules. The same bytes are also read as a ROS map YAML file.
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "fuzz_common.h"
#include "image/png.h"
#include "image/pnm.h"
#include "scenario/rosmap.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const dmiasim::image::SampleImage img = dmiasim::image::is_png(data, size)
                                                ? dmiasim::image::decode_png_map(data, size, "fuzz.png")
                                                : dmiasim::image::decode_pnm(data, size, "fuzz.pgm");
    (void)dmiasim::occupancy_grid(img, dmiasim::OccupancyRule{});
  } catch (const dmiasim::InputError&) {
  }
  try {
    const std::string& path = dmiasim::fuzz::scratch_file(".yaml", data, size);
    (void)dmiasim::read_ros_map_yaml(path, "fuzz.yaml");
  } catch (const dmiasim::InputError&) {
  }
  return 0;
}
