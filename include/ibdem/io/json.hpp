#pragma once
// A small JSON writer for report.json (no dependency needed for output only).
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "ibdem/util/number_text.hpp"

namespace ibdem {

class Json {
 public:
  static std::string quote(const std::string& s) {
    std::string o = "\"";
    for (char c : s) {
      switch (c) {
        case '"': o += "\\\""; break;
        case '\\': o += "\\\\"; break;
        case '\n': o += "\\n"; break;
        case '\t': o += "\\t"; break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            o += buf;
          } else {
            o += c;
          }
      }
    }
    return o + "\"";
  }
  static std::string number(double v) {
    if (!std::isfinite(v)) return "null";
    return shortest(v);  // round-trips: the fewest digits that read back exactly
  }

  // An object built member by member, in order.
  class Object {
   public:
    Object& add(const std::string& k, const std::string& raw_json) {
      items_.push_back(quote(k) + ": " + raw_json);
      return *this;
    }
    Object& num(const std::string& k, double v) { return add(k, number(v)); }
    Object& integer(const std::string& k, std::int64_t v) { return add(k, std::to_string(v)); }
    Object& str(const std::string& k, const std::string& v) { return add(k, quote(v)); }
    Object& null(const std::string& k) { return add(k, "null"); }
    std::string dump(int indent = 0) const {
      if (items_.empty()) return "{}";
      std::string pad(indent + 2, ' '), o = "{\n";
      for (std::size_t i = 0; i < items_.size(); ++i)
        o += pad + items_[i] + (i + 1 < items_.size() ? ",\n" : "\n");
      return o + std::string(indent, ' ') + "}";
    }

   private:
    std::vector<std::string> items_;
  };

  static std::string array(const std::vector<std::string>& raw_items) {
    std::string o = "[";
    for (std::size_t i = 0; i < raw_items.size(); ++i) o += (i ? ", " : "") + raw_items[i];
    return o + "]";
  }
};

}  // namespace ibdem
