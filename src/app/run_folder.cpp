// The output folder of `ibdem run` (run_folder.hpp).
#include "ibdem/app/run_folder.hpp"

#include <filesystem>
#include <system_error>

#include "ibdem/util/error.hpp"

namespace ibdem {

namespace fs = std::filesystem;

const std::vector<std::string>& run_outputs() {
  static const std::vector<std::string> names = {"report.json",   "checkpoint.h5", "checkpoint.h5.tmp",
                                                 "series.pvd",    "series.pvd.tmp", "scene.resolved.toml",
                                                 "gas_steps.csv", "probes",        "frames",
                                                 "renders"};
  return names;
}

std::vector<std::string> earlier_run_outputs(const std::string& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& n : run_outputs())
    if (fs::exists(fs::path(dir) / n, ec)) found.push_back(n);
  return found;
}

void prepare_run_folder(const std::string& dir, bool resume, bool overwrite) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError("--out " + dir + ": is a file, not a folder; give a folder for the run's outputs");
  const std::vector<std::string> old = earlier_run_outputs(dir);
  if (!old.empty() && !resume) {
    std::string list;
    for (const auto& n : old) list += (list.empty() ? "" : ", ") + n;
    if (!overwrite)
      throw InputError(dir + " holds an earlier run (" + list +
                       "); add --resume to continue it, --overwrite to replace it, or give another --out");
    for (const auto& n : old) {
      fs::remove_all(fs::path(dir) / n, ec);
      if (ec) throw InputError(dir + ": cannot remove the earlier run's " + n + " (" + ec.message() + ")");
    }
  }
  fs::create_directories(fs::path(dir) / "probes", ec);
  if (ec || !fs::is_directory(fs::path(dir) / "probes"))
    throw RunError((fs::path(dir) / "probes").string() + ": cannot make the run folder (" +
                   (ec ? ec.message() : std::string("a file of that name is in the way")) + ")");
}

}  // namespace ibdem
