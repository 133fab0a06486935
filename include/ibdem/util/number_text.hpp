#pragma once
// Numbers as text in their shortest round-trip form: the fewest digits that
// read back to the same double (std::to_chars), so a value echoed in a
// message, a report or a resolved scene is the value the user wrote
// (0.1 stays "0.1", 1.2345678e-7 keeps all its digits).
#include <charconv>
#include <cmath>
#include <string>

namespace ibdem {

inline std::string shortest(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}

}  // namespace ibdem
