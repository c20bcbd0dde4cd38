// The one error type for bad user input: where it is, which key, what is wrong, what would fix it.
#pragma once

#include <stdexcept>
#include <string>

namespace dmiasim {

/// A position in an input file. line and col are 1-based; 0 means unknown.
struct SourceLoc {
  std::string file;
  int line = 0;
  int col = 0;
};

/// Bad input found at the edge (scenario loader, map loaders, CLI). The program exits 2 on it.
/// what() is "file:line:col: key.path: problem; fix" (parts that are unknown are left out).
class InputError : public std::runtime_error {
 public:
  InputError(SourceLoc loc, std::string key_path, std::string problem, std::string fix);

  const SourceLoc& loc() const { return loc_; }
  const std::string& key_path() const { return key_path_; }
  const std::string& problem() const { return problem_; }
  const std::string& fix() const { return fix_; }

 private:
  SourceLoc loc_;
  std::string key_path_, problem_, fix_;
};

/// Formats the message the way InputError::what() does.
std::string format_input_error(const SourceLoc& loc, const std::string& key_path,
                               const std::string& problem, const std::string& fix);

/// Exit codes of the dmiasim command line.
inline constexpr int kExitOk = 0;
inline constexpr int kExitCheckFailed = 1;  ///< an expectation or comparison failed
inline constexpr int kExitBadInput = 2;     ///< bad scenario, map or command line
inline constexpr int kExitInternal = 3;     ///< an I/O or internal failure

}  // namespace dmiasim
