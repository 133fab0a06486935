#pragma once
// A run's output folder: what marks it as holding a run, and making it
// ready for a new run, a resumed one, or one that replaces the old.
#include <string>
#include <vector>

namespace ibdem {

// The files and folders a run writes into its folder (docs/outputs.md).
const std::vector<std::string>& run_outputs();

// The run outputs present in dir (empty: the folder holds no run).
std::vector<std::string> earlier_run_outputs(const std::string& dir);

// Throws InputError when dir is a file, or holds an earlier run and neither
// resume nor overwrite is given; with overwrite, removes the earlier run's
// outputs (and nothing else). Creates dir.
void prepare_run_folder(const std::string& dir, bool resume, bool overwrite);

}  // namespace ibdem
