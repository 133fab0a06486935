#pragma once
// Reads a scene file against the schema. Every problem is an InputError
// naming the file, line, key, what is wrong and what would be right.
#include <string>
#include <vector>

#include "ibdem/scene/scene.hpp"

namespace ibdem {

// `overrides`: "dotted.key=TOML_VALUE" (`--set`), applied to the parsed file
// before validation, so the schema checks them like keys of the file; e.g.
// "gas.cells=[40,60]", "dem.rayleigh_fraction=0.1", "bodies.0.shape.radius=1e-3"
// (numeric parts index arrays from 0). A bad key or value is an InputError
// naming "--set KEY=VALUE". The resolved scene lists them in its header.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
// The same from text (tests); `path` is used in messages and for relative files.
Scene load_scene_text(const std::string& text, const std::string& path,
                      const std::vector<std::string>& overrides = {});

// [dem] with every key at its schema default (tests and tools that build
// solvers without a scene file).
DemSettings dem_defaults();
// [gas] likewise, dt the schema's time_step (gravity and threads are left
// for the caller).
GasSettings gas_defaults();

}  // namespace ibdem
