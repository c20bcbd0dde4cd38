#include "core/number_text.h"

#include <charconv>
#include <cmath>
#include <system_error>

namespace dmiasim {

std::string shortest_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];  // the longest shortest form of a double is 24 characters
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  if (res.ec != std::errc()) return "nan";  // cannot happen with 32 bytes; kept total
  return std::string(buf, res.ptr);
}

}  // namespace dmiasim
