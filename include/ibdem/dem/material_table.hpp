#pragma once
// Materials, the contact parameters of each material pair ([[contacts]]),
// and the effective properties of every pair, computed once at set-up so
// the force loop does a table look-up, never a string compare.
#include <string>
#include <vector>

namespace ibdem {

struct MaterialSpec {
  std::string name;
  double density = 0, youngs_modulus = 0, poisson_ratio = 0;
};

// One [[contacts]] entry: what the pair's contacts need beside the materials.
struct ContactParams {
  double friction = 0;          // Coulomb mu
  double damping = 0;           // beta of Eqs. 34-35
  double rolling_friction = 0;  // mu_r of the rolling resistance (contact/rolling.hpp); 0: none
  double normal_stiffness = 0;  // k_n of the "hooke" law, N/m (0 with "hertz_mindlin")
};

struct PairProps {
  double e_star = 0;      // 1/E* = (1-v1^2)/E1 + (1-v2^2)/E2 (Hertz)
  double g_star = 0;      // 1/G* = (2-v1)/G1 + (2-v2)/G2 (Mindlin)
  double friction = 0;    // mu
  double damping = 0;     // beta of Eqs. 34-35
  double rolling_friction = 0;  // mu_r
  double stiffness = 0;   // k_n of a linear law, N/m
  double kt_kn = 0;       // K_t / K_n = 8 G* a / (2 E* a) = 4 G* / E*, for every law
  double kt_kn_sqrt = 0;  // its square root, for Eq. 35 from Eq. 34
};

class MaterialTable {
 public:
  MaterialTable() = default;
  // n x n pair properties, row-major.
  MaterialTable(int n, std::vector<PairProps> props) : n_(n), props_(std::move(props)) {}
  const PairProps& operator()(int a, int b) const { return props_[a * n_ + b]; }
  int count() const { return n_; }
  // The same table with every pair's damping beta replaced (settling, [dem] settle_damping).
  MaterialTable with_damping(double beta) const {
    MaterialTable t = *this;
    for (auto& p : t.props_) p.damping = beta;
    return t;
  }
  bool any_rolling() const {
    for (const auto& p : props_)
      if (p.rolling_friction > 0) return true;
    return false;
  }

 private:
  int n_ = 0;
  std::vector<PairProps> props_;
};

PairProps pair_props(const MaterialSpec& a, const MaterialSpec& b, const ContactParams& c);

}  // namespace ibdem
