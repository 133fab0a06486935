#pragma once
// Reading the triangles of an STL file as stored (private to ibdem_geometry;
// stl_surface.cpp repairs and checks them).
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "ibdem/util/vec.hpp"

namespace ibdem::stl {

struct Facet {
  Vec<3> normal;               // as stored (often zero)
  std::array<Vec<3>, 3> v;     // file units
};

struct Facets {
  std::string format;          // "ASCII" or "binary"
  std::vector<Facet> facets;
  std::size_t trailing_bytes = 0;  // binary: bytes after the last triangle
};

// Binary if the size is 84 + 50 n for the n of its header, unless the whole
// file is text beginning with "solid"; ASCII if it begins with "solid" and is
// text. Throws InputError naming the file if it is missing, empty, truncated,
// malformed or holds no triangles.
Facets read(const std::string& path);

}  // namespace ibdem::stl
