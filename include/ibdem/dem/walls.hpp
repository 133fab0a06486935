#pragma once
// Flat domain walls on the non-periodic faces, made of the wall material.
#include <vector>

namespace ibdem {

struct FlatWall {
  int axis;        // 0, 1, 2
  int side;        // -1: lower face (normal +axis into the domain), +1: upper face
  double coordinate;
};

}  // namespace ibdem
