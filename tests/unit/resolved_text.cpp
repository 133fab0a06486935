// Floats in their shortest round-trip form (util/number_text.hpp,
// scene/resolved_text.hpp; issue 20: "values echoed in their shortest
// round-trip form"): toml++'s 17-digit floats come back as the user wrote
// them, every other token is untouched, and the result is idempotent.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <random>

#include "ibdem/scene/resolved_text.hpp"
#include "ibdem/util/number_text.hpp"

using ibdem::shortest;
using ibdem::with_shortest_floats;

TEST_CASE("shortest() prints the fewest digits that read back exactly", "[unit][text]") {
  CHECK(shortest(0.1) == "0.1");
  CHECK(shortest(1e-5) == "1e-05");
  CHECK(shortest(101325.0) == "101325");
  CHECK(shortest(1.2345678912345) == "1.2345678912345");
  CHECK(shortest(-2.5e-300) == "-2.5e-300");
  // Round trip on random doubles of every magnitude: exact.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mant(1.0, 10.0);
  std::uniform_int_distribution<int> ex(-300, 300);
  for (int k = 0; k < 10000; ++k) {
    const double v = mant(rng) * std::pow(10.0, ex(rng));
    const std::string s = shortest(v);
    REQUIRE(std::strtod(s.c_str(), nullptr) == v);
    REQUIRE(s.size() <= 23);
  }
}

TEST_CASE("the resolved scene's floats are rewritten shortest, nothing else", "[unit][text]") {
  const std::string in =
      "# comment 0.10000000000000001 stays\n"
      "[dem]\n"
      "max_overlap = 0.10000000000000001\n"
      "count = 120\n"
      "time_step = 'auto'\n"
      "name = \"run 0.30000000000000004 \\\" 2.0000000000000004\"\n"
      "lower = [ 0.0, -0.0060000000000000001, 1.0000000000000001e-05 ]\n"
      "x_lower2 = 1.0\n"
      "big = 1e+300\n"
      "when = 1979-05-27\n";
  const std::string out = with_shortest_floats(in);
  CHECK(out ==
        "# comment 0.10000000000000001 stays\n"
        "[dem]\n"
        "max_overlap = 0.1\n"
        "count = 120\n"
        "time_step = 'auto'\n"
        "name = \"run 0.30000000000000004 \\\" 2.0000000000000004\"\n"
        "lower = [ 0.0, -0.006, 1e-05 ]\n"
        "x_lower2 = 1.0\n"
        "big = 1e+300\n"
        "when = 1979-05-27\n");
  CHECK(with_shortest_floats(out) == out);
}
