#pragma once
// Files of the tests that run the binary: a fresh folder per case under the
// system's temporary directory, and reading a file whole.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace ibdem::test {

// <tmp>/ibdem_<suite>_<pid>/<name>, emptied; its parent exists, it does not.
inline std::string fresh_dir(const std::string& suite, const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / ("ibdem_" + suite + "_" + std::to_string(getpid())) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d.parent_path());
  return d.string();
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace ibdem::test
