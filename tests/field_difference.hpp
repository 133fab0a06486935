#pragma once
// How far one field is from another: max |x - y| / max |y| (max |x - y|
// where y is all zero), for tests comparing a field with its reference.
#include <algorithm>
#include <cmath>
#include <vector>

namespace ibdem::test {

inline double max_relative_difference(const std::vector<double>& x, const std::vector<double>& y) {
  double err = 0, ref = 0;
  for (std::size_t q = 0; q < y.size(); ++q) {
    err = std::max(err, std::abs(x[q] - y[q]));
    ref = std::max(ref, std::abs(y[q]));
  }
  return ref > 0 ? err / ref : err;
}

}  // namespace ibdem::test
