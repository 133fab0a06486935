// [dem] settle_damping: a bed whose contacts are elastic (beta = 0, the
// paper's Table 1 gives no damping) comes to rest by friction alone, but
// slowly, and into a packing of its own; settled under a damping it rests
// sooner, packed as a damped bed would be, and from t = 0 every contact has
// its [[contacts]] damping again (the pair table is handed back).
// Measured here (2-D, 120 glass particles of 100 um in a 1.5 mm wide box,
// friction 0.3, at rest = rms speed below 5 mm/s): 0.0248 s of settling
// under settle_damping = 0.3, 0.0463 s elastic.
#include <catch2/catch.hpp>
#include <cstdio>
#include <sstream>

#include "ibdem/app/simulation.hpp"
#include "ibdem/scene/loader.hpp"

using namespace ibdem;

namespace {

Scene elastic_bed(const std::string& dem_extra) {
  std::ostringstream t;
  t << "[scene]\nname = \"elastic_bed\"\ndimensions = 2\nend_time = 1e-4\n"
    << "[domain]\nlower = [0.0, 0.0]\nupper = [0.0015, 0.003]\ngravity = [0.0, -9.81]\nwall_material = \"glass\"\n"
    << "[materials.glass]\ndensity = 2500.0\nyoungs_modulus = 8.7e9\npoisson_ratio = 0.3\n"
    << "[[contacts]]\npair = [\"glass\", \"glass\"]\nfriction = 0.3\ndamping = 0.0\n"
    << "[[particles]]\nmaterial = \"glass\"\ncount = 120\ndiameter = 100e-6\nsettle = true\n"
    << "[dem]\ntime_step = \"auto\"\nrayleigh_fraction = 0.3\nsettle_max_time = 0.1\n"
    << dem_extra;
  return load_scene_text(t.str(), "elastic_bed.toml");
}

}  // namespace

TEST_CASE("an elastic bed settles under settle_damping and runs elastic from t = 0", "[dem][verification]") {
  const Scene damped = elastic_bed("settle_damping = 0.3\n");
  REQUIRE(damped.dem.settle_damping == 0.3);
  Simulation<2> a(damped, 1);
  std::printf("settle_damping 0.3: settled %d after %.4f s\n", a.setup().settled, a.setup().settle_time);
  CHECK(a.setup().settled);
  CHECK(a.setup().settle_time < 0.1);
  // From t = 0 the contacts are the scene's: elastic.
  CHECK(a.dem().materials()(0, 0).damping == 0.0);

  const Scene elastic = elastic_bed("");
  REQUIRE(elastic.dem.settle_damping < 0);
  Simulation<2> b(elastic, 1);
  std::printf("elastic throughout: settled %d after %.4f s\n", b.setup().settled, b.setup().settle_time);
  CHECK(b.setup().settled);
  CHECK(a.setup().settle_time < 0.75 * b.setup().settle_time);
  CHECK(b.dem().materials()(0, 0).damping == 0.0);

  // A damping the contacts could not have is refused with its key.
  CHECK_THROWS_WITH(elastic_bed("settle_damping = 1.5\n"), Catch::Contains("settle_damping"));
}
