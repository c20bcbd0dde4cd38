#include "core/error.h"

namespace dmiasim {

std::string format_input_error(const SourceLoc& loc, const std::string& key_path,
                               const std::string& problem, const std::string& fix) {
  std::string out;
  if (!loc.file.empty()) {
    out += loc.file;
    if (loc.line > 0) {
      // append() rather than `":" + to_string(...)`: GCC 12 warns (-Wrestrict, a known false
      // positive) on the temporary concatenation.
      out.append(":").append(std::to_string(loc.line));
      if (loc.col > 0) out.append(":").append(std::to_string(loc.col));
    }
    out += ": ";
  }
  if (!key_path.empty()) out += key_path + ": ";
  out += problem;
  if (!fix.empty()) out += "; " + fix;
  return out;
}

InputError::InputError(SourceLoc loc, std::string key_path, std::string problem, std::string fix)
    : std::runtime_error(format_input_error(loc, key_path, problem, fix)),
      loc_(std::move(loc)),
      key_path_(std::move(key_path)),
      problem_(std::move(problem)),
      fix_(std::move(fix)) {}

}  // namespace dmiasim
