#pragma once
// Particle data as structure-of-arrays: one contiguous array per field.
// 2-D scenes: spheres moving in the x-y plane, spin about z only.
#include <cstdint>
#include <vector>

#include "ibdem/util/vec.hpp"

namespace ibdem {

template <int D>
struct Particles {
  std::vector<Vec<D>> x, v, f;          // position, velocity, force
  std::vector<Spin<D>> w, t;            // angular velocity, torque
  std::vector<double> radius, mass, inv_mass, inv_inertia;
  std::vector<std::int32_t> material, band;
  std::vector<std::int64_t> id;         // stable identity, survives sorting

  std::size_t size() const { return x.size(); }

  void resize(std::size_t n) {
    x.resize(n); v.resize(n); f.resize(n); w.resize(n); t.resize(n);
    radius.resize(n); mass.resize(n); inv_mass.resize(n); inv_inertia.resize(n);
    material.resize(n); band.resize(n); id.resize(n);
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

  // Reorders every field: new index k holds old index order[k].
  void permute(const std::vector<std::uint32_t>& order) {
    permute_field(x, order); permute_field(v, order); permute_field(f, order);
    permute_field(w, order); permute_field(t, order);
    permute_field(radius, order); permute_field(mass, order); permute_field(inv_mass, order);
    permute_field(inv_inertia, order); permute_field(material, order); permute_field(band, order);
    permute_field(id, order);
  }

  template <typename T>
  static void permute_field(std::vector<T>& a, const std::vector<std::uint32_t>& order) {
    std::vector<T> b(a.size());
    for (std::size_t k = 0; k < order.size(); ++k) b[k] = a[order[k]];
    a.swap(b);
  }
};

}  // namespace ibdem
