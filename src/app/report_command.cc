#include "app/report_command.h"

#include <CLI/CLI.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>  // renameat2
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>

#include "core/error.h"
#include "sweep/report.h"
#include "sweep/results.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;

std::string system_error(const std::string& what, const std::string& path, int err) {
  return what + " " + path + ": " + std::strerror(err);
}

// A temporary file beside its destination, until it is renamed onto it.
struct TempFile {
  std::string path;
  bool exists = false;
};

TempFile write_beside(const fs::path& dest, const std::string& text) { return {write_temp_beside(dest.string(), text), true}; }

// Moves both temporary files onto their destinations, or leaves both destinations as they were.
// The first is swapped in (renameat2 RENAME_EXCHANGE) so that it can be swapped back when the
// second rename fails; where the file system cannot swap, a new first file is removed instead.
void commit_both(TempFile& a, const fs::path& dest_a, TempFile& b, const fs::path& dest_b) {
  auto refuse_folder = [](const fs::path& dest) {
    struct stat st{};
    if (::lstat(dest.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
      throw SweepIoError("cannot write " + dest.string() + ": it is a folder");
    }
  };
  refuse_folder(dest_a);
  refuse_folder(dest_b);
  bool swapped = false;  // a.path now holds the old dest_a
  if (::renameat2(AT_FDCWD, a.path.c_str(), AT_FDCWD, dest_a.c_str(), RENAME_EXCHANGE) == 0) {
    swapped = true;
  } else if (errno == ENOENT || errno == EINVAL || errno == ENOSYS) {
    // No old file (or no exchange on this file system): a plain rename.
    if (::rename(a.path.c_str(), dest_a.c_str()) != 0) throw SweepIoError(system_error("cannot rename onto", dest_a.string(), errno));
    a.exists = false;
  } else {
    throw SweepIoError(system_error("cannot rename onto", dest_a.string(), errno));
  }
  // Test seam (tests/sweep/report_damage_test.cc): with DMIASIM_TEST_FAIL_SECOND_RENAME set, the
  // second rename fails as a refusing file system's would, so the swap back is tested.
  const bool fail_second = std::getenv("DMIASIM_TEST_FAIL_SECOND_RENAME") != nullptr;
  if (fail_second || ::rename(b.path.c_str(), dest_b.c_str()) != 0) {
    const int err = fail_second ? EACCES : errno;
    if (swapped) {
      ::renameat2(AT_FDCWD, a.path.c_str(), AT_FDCWD, dest_a.c_str(), RENAME_EXCHANGE);
    } else {
      ::unlink(dest_a.c_str());
    }
    throw SweepIoError(system_error("cannot rename onto", dest_b.string(), err));
  }
  b.exists = false;
  if (swapped) ::unlink(a.path.c_str());  // the old first file (a planted symlink is removed, not followed)
  a.exists = false;
}

// Writes both files or neither; on failure no temporary file is left. Returns the error text.
std::string write_both(const fs::path& csv_path, const std::string& csv, const fs::path& md_path, const std::string& md) {
  TempFile a, b;
  try {
    a = write_beside(csv_path, csv);
    b = write_beside(md_path, md);
    commit_both(a, csv_path, b, md_path);
    return "";
  } catch (const SweepIoError& e) {
    if (a.exists) ::unlink(a.path.c_str());
    if (b.exists) ::unlink(b.path.c_str());
    return e.what();
  }
}

}  // namespace

int run_report_command(const ReportCommandOptions& o, std::ostream& out, std::ostream& err) {
  if (o.dirs.empty()) {
    err << "dmiasim report: give at least one sweep folder\n";
    return kExitBadInput;
  }
  // A folder without results is a wrong argument (exit 2), not an I/O failure.
  for (const std::string& d : o.dirs) {
    std::error_code ec;
    const fs::path p = fs::is_directory(d, ec) ? fs::path(d) / "results.jsonl" : fs::path(d);
    if (!fs::is_regular_file(p, ec)) {
      err << "dmiasim report: " << p.string() << ": no results file; give sweep folders (dmiasim sweep --out DIR) "
          << "or results.jsonl files\n";
      return kExitBadInput;
    }
  }
  MergedResults merged;
  try {
    merged = merge_results(o.dirs);
  } catch (const SweepIoError& e) {
    err << "dmiasim report: " << e.what() << "\n";
    return kExitInternal;
  } catch (const InputError& e) {  // one run id with two different contents
    err << "dmiasim report: " << e.what() << "\n";
    return kExitBadInput;
  }
  for (const std::string& w : merged.warnings) err << "dmiasim report: " << w << "\n";
  if (merged.malformed > 0) {
    err << "dmiasim report: skipped " << merged.malformed << (merged.malformed == 1 ? " line that is" : " lines that are")
        << " not a result (not counted as runs)\n";
  }
  if (merged.records.empty()) {
    err << "dmiasim report: no finished runs in " << o.dirs.front() << (o.dirs.size() > 1 ? " and the others" : "") << "\n";
    return kExitBadInput;
  }
  const std::vector<ReportRow> rows = group_results(merged);
  const std::string markdown = report_markdown(rows, param_keys(merged));
  const std::string prefix = o.out_prefix.empty() ? (fs::path(o.dirs.front()) / "report").string() : o.out_prefix;
  std::error_code ec;
  const fs::path parent = fs::path(prefix).parent_path();
  if (!parent.empty()) {
    fs::create_directories(parent, ec);
    if (ec) {
      err << "dmiasim report: cannot create " << parent.string() << ": " << ec.message() << "; nothing written\n";
      return kExitInternal;
    }
  }
  if (const std::string problem = write_both(prefix + ".csv", report_csv(merged), prefix + ".md", markdown); !problem.empty()) {
    err << "dmiasim report: " << problem << "; " << prefix << ".csv and " << prefix << ".md are as they were\n";
    return kExitInternal;
  }
  out << markdown;
  out << "\n" << merged.records.size() << (merged.records.size() == 1 ? " run in " : " runs in ") << rows.size()
      << (rows.size() == 1 ? " combination" : " combinations");
  if (merged.duplicates > 0) {
    out << " (" << merged.duplicates << (merged.duplicates == 1 ? " duplicate run id dropped)" : " duplicate run ids dropped)");
  }
  out << "; wrote " << prefix << ".csv and " << prefix << ".md\n";
  return kExitOk;
}

void add_report_command(CLI::App& app, std::function<int()>& action) {
  auto opts = std::make_shared<ReportCommandOptions>();
  CLI::App* cmd = app.add_subcommand("report", "Merge sweep folders into a per-run CSV and a Markdown table of means with 95% CIs");
  cmd->add_option("dirs", opts->dirs, "Sweep folders (or results.jsonl files); a run seen twice counts once, a run id with two contents is an error")->required();
  cmd->add_option("--out", opts->out_prefix, "Write PREFIX.csv and PREFIX.md (default <first DIR>/report)");
  cmd->footer(
      "Lines that are not a run are skipped with a warning and a count. Exit codes: 0 ok, 2 a folder without "
      "results.jsonl, no finished runs, or one run id with two different contents, 3 a read or write error.");
  cmd->callback([opts, &action] { action = [opts] { return run_report_command(*opts, std::cout, std::cerr); }; });
}

}  // namespace dmiasim
