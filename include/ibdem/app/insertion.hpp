#pragma once
// Creating the particles of a scene: random non-overlapping insertion with
// Gaussian diameters, or a CSV file of positions, velocities and diameters.
#include <functional>
#include <random>

#include "ibdem/dem/particles.hpp"
#include "ibdem/scene/scene.hpp"

namespace ibdem {

// True if a sphere at x of radius r would overlap a body (random insertion
// rejects such places).
template <int D>
using InsideSolid = std::function<bool(const Vec<D>& x, double r)>;

// Appends every species of the scene to `p`, ids 0..N-1 in order.
// Throws InputError when a region cannot hold its particles or a file is bad.
template <int D>
void create_particles(const Scene& s, std::mt19937_64& rng, Particles<D>& p, const InsideSolid<D>& in_solid = {});

// Reads x,y[,z],vx,vy[,vz],diameter (header line optional).
struct FileParticle {
  Vec3d x{}, v{};
  double diameter = 0;
};
std::vector<FileParticle> read_particle_csv(const std::string& path, int dimensions);
// The same file row by row, holding none of it (the smallest diameter of a
// 1e6-particle file without 56 MB of rows). Throws InputError naming the
// file and line of a bad row.
void scan_particle_csv(const std::string& path, int dimensions, const std::function<void(const FileParticle&)>& row);

}  // namespace ibdem
