// The body probes on hand-made states: the residence index of Eqs. 31-32,
// the annulus void fraction, and a free 3-D body's torque-free rotation.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ibdem/probes/probe.hpp"

using namespace ibdem;
namespace fs = std::filesystem;

namespace {
Scene probe_scene(const std::string& type, const std::string& split = "top_bottom") {
  Scene s;
  s.file = "probe_scene.toml";
  s.dimensions = 2;
  s.lower = {0, 0, 0};
  s.upper = {0.01, 0.01, 0};
  s.gravity = {0, -9.81, 0};
  ProbeSpec p;
  p.name = type;
  for (const auto& k : kProbeKinds)
    if (type == k.name) p.kind = k.kind;
  p.body = "tube";
  p.thickness = 1e-3;
  p.split_left_right = split == "left_right";
  p.interval = 0;
  s.probes.push_back(p);
  return s;
}
std::vector<RigidBody<2>> tube() {
  std::vector<RigidBody<2>> b;
  b.emplace_back("tube", std::shared_ptr<const SolidShape>(make_cylinder(2e-3, {{0, 0, 1}}, 0)), BodyMotion{}, 0,
                 Vec<2>{{0.005, 0.005}}, 1e-4);
  return b;
}
}  // namespace

TEST_CASE("residence index: half the particles always in the annulus gives I = 1", "[ibm][probe]") {
  const Scene s = probe_scene("residence_index");
  auto bodies = tube();
  PeriodicFrame<2> frame;
  Particles<2> p;
  // 10 particles 0.5 mm from the surface (inside the 1 mm annulus), 10 far away.
  for (int i = 0; i < 20; ++i) {
    const double ang = 2 * M_PI * i / 20, r = i % 2 ? 2.5e-3 : 4.5e-3;
    p.add({{0.005 + r * std::cos(ang), 0.005 + r * std::sin(ang)}}, Vec<2>::zero(), 0.0, 5e-5, 2500, 0, i);
  }
  auto probes = make_body_probes<2>(s, bodies, 1e-4);
  REQUIRE(probes.size() == 1);
  fs::create_directories("body_probes");
  probes[0]->open("body_probes");
  for (int k = 0; k <= 100; ++k) probes[0]->sample(k * 1e-3, ProbeInput<2>{p, nullptr, &bodies, &frame});
  double I = -1, tm = -1;
  for (const auto& [key, v] : probes[0]->summary()) {
    if (key == "I") I = v;
    if (key == "t_mean") tm = v;
  }
  // t_i = 0.1 s for half, 0 for the rest: t_mean = 0.05 s (Eq. 32), and
  // every |t_i - t_mean| / t_mean = 1, so I = 1 (Eq. 31).
  CHECK(tm == Approx(0.05).epsilon(1e-12));
  CHECK(I == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("annulus void fraction of known particle volumes in each half", "[ibm][probe]") {
  const Scene s = probe_scene("annulus_void_fraction", "left_right");
  auto bodies = tube();
  PeriodicFrame<2> frame;
  Particles<2> p;
  // 30 particles of r = 50 um in the left half of the annulus, none right.
  for (int i = 0; i < 30; ++i) {
    const double ang = M_PI / 2 + M_PI * (i + 0.5) / 30;
    p.add({{0.005 + 2.5e-3 * std::cos(ang), 0.005 + 2.5e-3 * std::sin(ang)}}, Vec<2>::zero(), 0.0, 5e-5, 2500, 0, i);
  }
  auto probes = make_body_probes<2>(s, bodies, 1e-4);
  fs::create_directories("body_probes");
  probes[0]->open("body_probes");
  probes[0]->sample(0.0, ProbeInput<2>{p, nullptr, &bodies, &frame});
  probes[0]->flush();
  std::ifstream in("body_probes/annulus_void_fraction.csv");
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  CHECK(header == "t,left,right,body_x,body_y");
  std::stringstream ss(row);
  double t, left, right;
  char c;
  ss >> t >> c >> left >> c >> right;
  // Half annulus: pi (3^2 - 2^2) mm^2 / 2 x depth 0.1 mm.
  const double half = M_PI * (9e-6 - 4e-6) / 2 * 1e-4;
  const double vp = 30 * 4.0 / 3.0 * M_PI * std::pow(5e-5, 3);
  // The region volume is integrated on a grid of thickness / 20: 0.5 %.
  CHECK(left == Approx(1 - vp / half).epsilon(5e-3));
  CHECK(right == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("a free 3-D body: torque-free rotation keeps its angular momentum and energy", "[ibm]") {
  BodyMotion m;
  m.kind = BodyMotion::Kind::Free;
  m.density = 1000;
  RigidBody<3> b("brick", std::shared_ptr<const SolidShape>(make_box({{3e-3, 2e-3, 1e-3}})), m, 0, Vec<3>::zero(), 1.0);
  // Mass and inertia from the geometry: m = rho 8 abc, I_xx = m (b^2 + c^2) / 3 (half extents).
  const double mass = 1000 * 8 * 3e-3 * 2e-3 * 1e-3;
  CHECK(b.mass() == Approx(mass).epsilon(1e-12));
  CHECK(b.body_inertia()[0] == Approx(mass * (4e-6 + 1e-6) / 3).epsilon(1e-12));
  // Spin it up about a non-principal axis with a short torque, then let it tumble.
  const double dt = 1e-5;
  for (int k = 0; k < 10; ++k) b.integrate(dt, Vec<3>::zero(), Vec<3>{{2e-4, 1e-4, 3e-4}});
  auto angular_momentum = [&]() {
    const auto& R = b.rotation();
    const auto& Ib = b.body_inertia();
    // L = R I_b R^T w
    double wb[3], Lb[3];
    const Vec<3> w = b.angular_velocity();
    for (int i = 0; i < 3; ++i) wb[i] = R[i] * w[0] + R[3 + i] * w[1] + R[6 + i] * w[2];
    for (int i = 0; i < 3; ++i) Lb[i] = Ib[3 * i] * wb[0] + Ib[3 * i + 1] * wb[1] + Ib[3 * i + 2] * wb[2];
    Vec<3> L;
    for (int i = 0; i < 3; ++i) L[i] = R[3 * i] * Lb[0] + R[3 * i + 1] * Lb[1] + R[3 * i + 2] * Lb[2];
    return std::make_pair(L, 0.5 * (wb[0] * Lb[0] + wb[1] * Lb[1] + wb[2] * Lb[2]));
  };
  const auto [L0, E0] = angular_momentum();
  // The impulse gave L = sum T dt exactly (Eq. 29 with no gyroscopic torque at rest).
  CHECK(L0[0] == Approx(2e-8).epsilon(1e-2));
  for (int k = 0; k < 20000; ++k) b.integrate(dt, Vec<3>::zero(), Vec<3>::zero());
  const auto [L1, E1] = angular_momentum();
  const double dL = norm(L1 - L0) / norm(L0), dE = std::abs(E1 - E0) / E0;
  std::printf("torque-free tumbling, 20,000 steps: |dL|/|L| %.2e, dE/E %.2e, |w| dt %.2e\n", dL, dE,
              norm(b.angular_velocity()) * dt);
  // dL/dt = T integrated exactly, the rotation by the exact exponential map:
  // L to round-off; the energy at second order in |w| dt.
  CHECK(dL < 1e-12);
  CHECK(dE < 1e-5);  // measured 1.3e-7
}
