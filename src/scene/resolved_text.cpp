// Floats of a TOML text in their shortest form (scene/resolved_text.hpp).
#include "ibdem/scene/resolved_text.hpp"

#include <cctype>
#include <cstdlib>

#include "ibdem/util/number_text.hpp"

namespace ibdem {

namespace {

bool word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-'; }

// Length of a float literal at s[i] ([-+] digits [. digits] [e [-+] digits],
// with a fraction or an exponent), or 0.
std::size_t float_length(const std::string& s, std::size_t i) {
  std::size_t k = i;
  auto digits = [&] {
    const std::size_t b = k;
    while (k < s.size() && std::isdigit(static_cast<unsigned char>(s[k]))) ++k;
    return k > b;
  };
  if (k < s.size() && (s[k] == '-' || s[k] == '+')) ++k;
  if (!digits()) return 0;
  bool is_float = false;
  if (k < s.size() && s[k] == '.') {
    ++k;
    if (!digits()) return 0;
    is_float = true;
  }
  if (k < s.size() && (s[k] == 'e' || s[k] == 'E')) {
    ++k;
    if (k < s.size() && (s[k] == '-' || s[k] == '+')) ++k;
    if (!digits()) return 0;
    is_float = true;
  }
  if (k < s.size() && word_char(s[k])) return 0;  // part of a key, a date or a word
  return is_float ? k - i : 0;
}

}  // namespace

std::string with_shortest_floats(const std::string& t) {
  std::string out;
  out.reserve(t.size());
  std::size_t i = 0;
  while (i < t.size()) {
    const char c = t[i];
    if (c == '#') {  // a comment, to the end of its line
      const std::size_t e = t.find('\n', i);
      const std::size_t n = e == std::string::npos ? t.size() - i : e - i;
      out.append(t, i, n);
      i += n;
    } else if (c == '"' || c == '\'') {  // a string (basic strings may escape their quote)
      std::size_t k = i + 1;
      while (k < t.size() && t[k] != c && t[k] != '\n') k += (c == '"' && t[k] == '\\') ? 2 : 1;
      k = std::min(k + 1, t.size());
      out.append(t, i, k - i);
      i = k;
    } else if ((i == 0 || !word_char(t[i - 1])) && float_length(t, i) > 0) {
      const std::size_t n = float_length(t, i);
      const std::string lit = t.substr(i, n);
      std::string s = shortest(std::strtod(lit.c_str(), nullptr));
      if (s.find_first_of(".e") == std::string::npos) s += ".0";  // still a float: 1.0, not 1
      out += s;
      i += n;
    } else {
      out += c;
      ++i;
    }
  }
  return out;
}

}  // namespace ibdem
