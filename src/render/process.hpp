#pragma once
// Running another program (ffmpeg, ibdem-render-egl) without a shell.
#include <string>
#include <vector>

namespace ibdem::render {

// Runs argv[0] (a path, or a name looked up on PATH) with argv and waits;
// its exit code (128 + signal if killed; 127 if it could not start).
// `log` non-empty: stdout and stderr go to that file, else they are shared.
int run_process(const std::vector<std::string>& argv, const std::string& log = "");

// The first executable `name` in a directory of PATH, or "".
std::string find_on_path(const std::string& name);

}  // namespace ibdem::render
