#pragma once
// The state of a set of contacts (dem_solver.hpp): per listed pair, or per
// particle against a wall or a body.
#include <cstdint>
#include <vector>

#include "ibdem/dem/contact/contact_law.hpp"
#include "ibdem/dem/particles.hpp"

namespace ibdem {

// The state of a set of contacts: the tangential spring of each, and the
// rolling spring when some pair resists rolling (else empty).
template <int D>
struct ContactStore {
  std::vector<contact::TangentialHistory<D>> hist;
  std::vector<Spin<D>> roll;
  void assign(std::size_t n, bool rolling) {
    hist.assign(n, {Vec<D>::zero(), 0.0});
    roll.assign(rolling ? n : 0, spin_zero<D>());
  }
  void permute(const std::vector<std::uint32_t>& order) {
    Particles<D>::permute_field(hist, order);
    if (!roll.empty()) Particles<D>::permute_field(roll, order);
  }
};

}  // namespace ibdem
