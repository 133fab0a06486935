#pragma once
// Bodies in a domain with periodic axes: a bounded body is seen through its
// nearest periodic image, so the gas and the particles on the other side
// of a periodic boundary feel it; a container (an inverted or infinite
// solid) has no images.
#include <array>
#include <cmath>

#include "ibdem/ibm/rigid_body.hpp"

namespace ibdem {

template <int D>
struct PeriodicFrame {
  std::array<bool, D> periodic{};
  Vec<D> lower = Vec<D>::zero(), length = Vec<D>::zero();

  Vec<D> wrap(Vec<D> x) const {
    for (int a = 0; a < D; ++a)
      if (periodic[a]) x[a] = lower[a] + std::fmod(std::fmod(x[a] - lower[a], length[a]) + length[a], length[a]);
    return x;
  }
  // Minimum-image displacement x - c.
  Vec<D> delta(const Vec<D>& x, const Vec<D>& c) const {
    Vec<D> r = x - c;
    for (int a = 0; a < D; ++a)
      if (periodic[a]) r[a] -= length[a] * std::round(r[a] / length[a]);
    return r;
  }
  // The point x as the body sees it: its minimum image about the centre of
  // the body's box (bounded bodies; right for a body shorter than the
  // period) or wrapped into the domain (containers).
  Vec<D> image_of(const RigidBody<D>& body, const Vec<D>& x) const {
    if (!body.shape().bounded()) return wrap(x);
    const Vec<D> c = body.image_center();
    return c + delta(x, c);
  }
};

}  // namespace ibdem
