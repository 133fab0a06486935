#pragma once
// Reads a scene file against the schema. Every problem is an InputError
// naming the file, line, key, what is wrong and what would be right.
#include <string>

#include "ibdem/scene/scene.hpp"

namespace ibdem {

Scene load_scene(const std::string& path);
// The same from text (tests); `path` is used in messages and for relative files.
Scene load_scene_text(const std::string& text, const std::string& path);

}  // namespace ibdem
