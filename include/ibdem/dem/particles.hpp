#pragma once
// Particle data as structure-of-arrays: one contiguous array per field.
// 2-D scenes: spheres moving in the x-y plane, spin about z only.
// for_each_field is the one list of the fields: resizing, sorting,
// checkpoints and frames all walk it.
#include <cstdint>
#include <type_traits>
#include <vector>

#include "ibdem/util/vec.hpp"

namespace ibdem {

// A field's names: in checkpoints, and in frames ("" = not written there)
// with its unit.
struct ParticleField {
  const char* name;
  const char* frame_name;
  const char* unit;
  bool output;  // read by the outputs (frames, probes, report): what a gathered view holds on several ranks
};

// Resizes a vector; when it must grow, to 5 % above the new size instead of
// the library's doubling (the ghosts a rank appends at every rebuild would
// otherwise double every particle field and contact row; issue 19).
template <typename T>
void grow_to(std::vector<T>& a, std::size_t n, const T& fill = T{}) {
  if (n > a.capacity()) a.reserve(n + n / 20);
  a.resize(n, fill);
}

template <int D>
struct Particles {
  std::vector<Vec<D>> x, v, f;          // position, velocity, force
  std::vector<Spin<D>> w, t;            // angular velocity, torque
  std::vector<double> radius, mass, inv_mass, inv_inertia;
  std::vector<std::int32_t> material, band;
  std::vector<std::int64_t> id;         // stable identity, survives sorting

  std::size_t size() const { return x.size(); }

  // fn(ParticleField, field vector) for every field, in a fixed order
  // (P: Particles<D>, const or not).
  template <typename P, typename F>
  static void for_each_field(P& p, F&& fn) {
    fn(ParticleField{"x", "", "m", true}, p.x);  // frames: the points
    fn(ParticleField{"v", "velocity", "m/s", true}, p.v);
    fn(ParticleField{"f", "", "N", false}, p.f);
    fn(ParticleField{"w", "angular_velocity", "rad/s", true}, p.w);
    fn(ParticleField{"t", "", "N m", false}, p.t);
    fn(ParticleField{"radius", "", "m", true}, p.radius);  // frames: the diameter
    fn(ParticleField{"mass", "", "kg", false}, p.mass);
    fn(ParticleField{"inv_mass", "", "1/kg", false}, p.inv_mass);
    fn(ParticleField{"inv_inertia", "", "1/(kg m^2)", false}, p.inv_inertia);
    fn(ParticleField{"material", "material", "-", true}, p.material);
    fn(ParticleField{"band", "band", "-", true}, p.band);
    fn(ParticleField{"id", "id", "-", true}, p.id);
  }

  void reserve(std::size_t n) {
    for_each_field(*this, [n](const ParticleField&, auto& a) { a.reserve(n); });
  }
  void resize(std::size_t n) {
    for_each_field(*this, [n](const ParticleField&, auto& a) { grow_to(a, n); });
  }

  // Adds a solid sphere of the given density (I = 2/5 m R^2).
  void add(const Vec<D>& pos, const Vec<D>& vel, const Spin<D>& spin, double r, double density,
           int mat, std::int64_t pid) {
    const double m = density * 4.0 / 3.0 * 3.14159265358979323846 * r * r * r;
    x.push_back(pos); v.push_back(vel); f.push_back(Vec<D>::zero());
    w.push_back(spin); t.push_back(spin_zero<D>());
    radius.push_back(r); mass.push_back(m); inv_mass.push_back(1.0 / m);
    inv_inertia.push_back(1.0 / (0.4 * m * r * r));
    material.push_back(mat); band.push_back(0); id.push_back(pid);
  }

  // Keeps the rows `rows` (in that order) and nothing else, every field
  // reallocated at its new size.
  void keep(const std::vector<std::uint32_t>& rows) {
    for_each_field(*this, [&](const ParticleField&, auto& a) {
      std::decay_t<decltype(a)> b(rows.size());
      for (std::size_t k = 0; k < rows.size(); ++k) b[k] = a[rows[k]];
      a.swap(b);
    });
  }

  // Reorders every field: new index k holds old index order[k].
  void permute(const std::vector<std::uint32_t>& order) {
    for_each_field(*this, [&](const ParticleField&, auto& a) { permute_field(a, order); });
  }

  template <typename T>
  static void permute_field(std::vector<T>& a, const std::vector<std::uint32_t>& order) {
    std::vector<T> b(a.size());
    for (std::size_t k = 0; k < order.size(); ++k) b[k] = a[order[k]];
    a.swap(b);
  }
};

}  // namespace ibdem
