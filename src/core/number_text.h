// Numbers as text for CSV and Markdown: the shortest decimal that reads back as the same double
// (std::to_chars without a precision), so 33.585554 prints as 33.585554, never 33.585554000000002.
#pragma once

#include <string>

namespace dmiasim {

/// Shortest round-trip text of v ("0.1", "59", "1e+300"); "nan", "inf", "-inf" for non-finite v.
std::string shortest_number(double v);

}  // namespace dmiasim
