#pragma once
// Flat domain walls on the non-periodic faces, each of its own material and
// moving in its own plane at a fixed velocity ([domain.walls.<face>]).
#include <array>
#include <vector>

namespace ibdem {

struct FlatWall {
  int axis;        // 0, 1, 2
  int side;        // -1: lower face (normal +axis into the domain), +1: upper face
  double coordinate;
  int material = 0;                     // index into the material table
  std::array<double, 3> velocity{};     // in-plane velocity, m/s (component along axis is 0)
};

// What the particles exert on one wall: the force of the last evaluation and
// its time integral since t = 0 (sum of F dt over the DEM steps), N and N s.
template <class V>
struct WallLoad {
  V force{};
  V impulse{};
};

}  // namespace ibdem
