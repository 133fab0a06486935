#pragma once
// Effective contact properties of every material pair, computed once at
// set-up so the force loop does a table look-up, never a string compare.
#include <vector>

#include "ibdem/scene/scene.hpp"

namespace ibdem {

struct PairProps {
  double e_star = 0;    // 1/E* = (1-v1^2)/E1 + (1-v2^2)/E2 (Hertz)
  double g_star = 0;    // 1/G* = (2-v1)/G1 + (2-v2)/G2 (Mindlin)
  double friction = 0;  // mu
  double damping = 0;   // beta of Eqs. 34-35
  double kt_kn_sqrt = 0;  // sqrt(K_t / K_n) = sqrt(8 G* a / (2 E* a)), for Eq. 35 from Eq. 34
};

class MaterialTable {
 public:
  MaterialTable() = default;
  explicit MaterialTable(const Scene& s);
  // n x n pair properties, row-major (tests and tools).
  MaterialTable(int n, std::vector<PairProps> props) : n_(n), props_(std::move(props)) {}
  const PairProps& operator()(int a, int b) const { return props_[a * n_ + b]; }
  int count() const { return n_; }

 private:
  int n_ = 0;
  std::vector<PairProps> props_;
};

PairProps pair_props(const MaterialSpec& a, const MaterialSpec& b, double friction, double damping);

}  // namespace ibdem
