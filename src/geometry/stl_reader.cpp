// STL files, ASCII and binary (the format of 3D Systems' StereoLithography
// Interface Specification, 1988/1989): a binary file is an 80-byte header, a
// little-endian uint32 triangle count n and n records of 50 bytes (normal,
// three vertices as float32, a uint16 attribute).
#include "stl_reader.hpp"

#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include "ibdem/util/error.hpp"

namespace ibdem::stl {
namespace {

constexpr std::size_t kHeader = 84, kRecord = 50;

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw InputError(path + ": " + what); }

std::string read_all(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) fail(path, "cannot open the file (missing or unreadable); expected an STL surface");
  std::ostringstream s;
  s << f.rdbuf();
  if (f.bad()) fail(path, "reading the file failed");
  return s.str();
}

// Keywords are matched without regard to case ("ENDLOOP" occurs in the wild).
bool is_keyword(std::string_view w, std::string_view keyword) {
  if (w.size() != keyword.size()) return false;
  for (std::size_t i = 0; i < w.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(w[i])) != keyword[i]) return false;
  return true;
}

bool begins_with_solid(const std::string& b) {
  std::size_t i = 0;
  while (i < b.size() && (b[i] == ' ' || b[i] == '\t' || b[i] == '\r' || b[i] == '\n')) ++i;
  return i + 5 <= b.size() && is_keyword(std::string_view(b).substr(i, 5), "solid");
}

// Text: no control bytes but tab, line feed, vertical tab, form feed and
// carriage return. The float32 records of a binary file nearly always hold
// some (the attribute word is usually 0), an ASCII file none.
bool is_text(const std::string& b) {
  for (unsigned char c : b)
    if (c < 0x20 && !(c >= 0x09 && c <= 0x0d)) return false;
  return true;
}

std::uint32_t le_u32(const char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap32(v);
  return v;
}

float le_f32(const char* p) {
  std::uint32_t v = le_u32(p);
  float f;
  std::memcpy(&f, &v, 4);
  return f;
}

Facets read_binary(const std::string& path, const std::string& b) {
  Facets out;
  out.format = "binary";
  const std::uint64_t n = le_u32(b.data() + 80);
  const std::uint64_t need = kHeader + kRecord * n;
  if (b.size() < need) {
    std::ostringstream m;
    m << "truncated binary STL: the header declares " << n << " triangles (" << need << " bytes) but the file has "
      << b.size() << " bytes (" << (b.size() - kHeader) / kRecord << " whole triangles); re-export the surface";
    fail(path, m.str());
  }
  if (n == 0) fail(path, "the binary STL declares 0 triangles; an immersed body needs a closed surface");
  out.trailing_bytes = b.size() - need;
  out.facets.resize(n);
  for (std::uint64_t t = 0; t < n; ++t) {
    const char* r = b.data() + kHeader + kRecord * t;
    Facet& f = out.facets[t];
    for (int k = 0; k < 3; ++k) f.normal[k] = le_f32(r + 4 * k);
    for (int v = 0; v < 3; ++v)
      for (int k = 0; k < 3; ++k) f.v[v][k] = le_f32(r + 12 + 12 * v + 4 * k);
    for (int v = 0; v < 3; ++v)
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(f.v[v][k])) {
          std::ostringstream m;
          m << "triangle " << t + 1 << " has a non-finite coordinate; the file is damaged";
          fail(path, m.str());
        }
  }
  return out;
}

// Whitespace-separated words with their line numbers.
class Words {
 public:
  Words(const std::string& path, const std::string& b) : path_(path), b_(b) {}
  bool next(std::string_view& w) {
    while (i_ < b_.size() && std::isspace(static_cast<unsigned char>(b_[i_]))) {
      if (b_[i_] == '\n') ++line_;
      ++i_;
    }
    if (i_ >= b_.size()) return false;
    const std::size_t s = i_;
    while (i_ < b_.size() && !std::isspace(static_cast<unsigned char>(b_[i_]))) ++i_;
    w = std::string_view(b_).substr(s, i_ - s);
    return true;
  }
  void skip_line() {
    while (i_ < b_.size() && b_[i_] != '\n') ++i_;
  }
  std::string_view word(const char* what) {
    std::string_view w;
    if (!next(w)) error(std::string("the file ends before ") + what + "; it looks truncated");
    return w;
  }
  void expect(const char* keyword) {
    std::string_view w;
    const bool more = next(w);
    if (more && is_keyword(w, keyword)) return;
    std::ostringstream m;
    m << "expected '" << keyword << "', found ";
    if (more) m << "'" << w << "'"; else m << "the end of the file; it looks truncated";
    error(m.str());
  }
  double number(const char* what) {
    std::string_view w = word(what);
    if (!w.empty() && w[0] == '+') w.remove_prefix(1);
    double x = 0;
    const auto r = std::from_chars(w.data(), w.data() + w.size(), x);
    if (r.ec != std::errc() || r.ptr != w.data() + w.size() || !std::isfinite(x))
      error(std::string("expected a finite number for ") + what + ", found '" + std::string(w) + "'");
    return x;
  }
  [[noreturn]] void error(const std::string& what) const {
    std::ostringstream m;
    m << "line " << line_ << " of the ASCII STL: " << what;
    fail(path_, m.str());
  }

 private:
  const std::string& path_;
  const std::string& b_;
  std::size_t i_ = 0;
  int line_ = 1;
};

// solid NAME { facet normal n n n  outer loop  vertex x y z (x3)  endloop
// endfacet } endsolid NAME; several solids may follow one another.
Facets read_ascii(const std::string& path, const std::string& b) {
  Facets out;
  out.format = "ASCII";
  Words in(path, b);
  std::string_view w;
  while (in.next(w)) {
    if (!is_keyword(w, "solid")) in.error("expected 'solid', found '" + std::string(w) + "'");
    in.skip_line();  // the solid's name
    for (;;) {
      w = in.word("'endsolid'");
      if (is_keyword(w, "endsolid")) {
        in.skip_line();
        break;
      }
      if (!is_keyword(w, "facet")) in.error("expected 'facet' or 'endsolid', found '" + std::string(w) + "'");
      Facet f;
      in.expect("normal");
      for (int k = 0; k < 3; ++k) f.normal[k] = in.number("the facet normal");
      in.expect("outer");
      in.expect("loop");
      int count = 0;
      for (;;) {
        w = in.word("'endloop'");
        if (is_keyword(w, "endloop")) break;
        if (!is_keyword(w, "vertex")) in.error("expected 'vertex' or 'endloop', found '" + std::string(w) + "'");
        Vec<3> p;
        for (int k = 0; k < 3; ++k) p[k] = in.number("a vertex coordinate");
        if (count < 3) f.v[count] = p;
        ++count;
      }
      if (count != 3)
        in.error("a facet with " + std::to_string(count) + " vertices; STL facets are triangles (3 vertices)");
      in.expect("endfacet");
      out.facets.push_back(f);
    }
  }
  if (out.facets.empty()) fail(path, "the ASCII STL holds no facets; an immersed body needs a closed surface");
  return out;
}

}  // namespace

Facets read(const std::string& path) {
  const std::string b = read_all(path);
  if (b.empty()) fail(path, "the file is empty; expected an STL surface");
  const bool text = is_text(b);
  if (text && begins_with_solid(b)) return read_ascii(path, b);
  if (b.size() >= kHeader && b.size() == kHeader + kRecord * std::uint64_t{le_u32(b.data() + 80)})
    return read_binary(path, b);
  if (text)
    fail(path, "not an STL file: text that does not begin with 'solid', and its size is not that of a binary STL");
  if (b.size() < kHeader) {
    std::ostringstream m;
    m << "truncated or not an STL file: " << b.size() << " bytes, and a binary STL has at least " << kHeader
      << " (header and triangle count)";
    fail(path, m.str());
  }
  return read_binary(path, b);
}

}  // namespace ibdem::stl
