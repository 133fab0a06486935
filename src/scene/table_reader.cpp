#include "table_reader.hpp"

#include <algorithm>
#include <sstream>

#include "ibdem/util/number_text.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem {

std::string at(const std::string& file, int line) {
  return line > 0 ? file + ":" + std::to_string(line) + ": " : file + ": ";
}

std::string at(const std::string& file, const toml::source_region& src) {
  if (src.path && src.path->rfind("--set ", 0) == 0) return file + ": " + *src.path + ": ";
  return at(file, static_cast<int>(src.begin.line));
}

static std::string show(const toml::node& n) {
  std::ostringstream s;
  if (n.is_string())
    s << '"' << n.as_string()->get() << '"';
  else if (auto a = n.as_array()) {
    s << "[";
    for (std::size_t k = 0; k < a->size(); ++k) s << (k ? ", " : "") << show(*a->get(k));
    s << "]";
  }
  else if (n.is_table())
    s << "{ ... }";
  else if (auto i = n.as_integer())
    s << i->get();
  else if (auto f = n.as_floating_point())
    s << shortest(f->get());
  else if (auto b = n.as_boolean())
    s << (b->get() ? "true" : "false");
  return s.str();
}

TableReader::TableReader(const toml::table& t, const schema::TableSpec& spec, std::string file,
                         std::string where, toml::table& out, std::string type_value)
    : t_(t), spec_(spec), file_(std::move(file)), where_(std::move(where)), out_(out),
      type_(std::move(type_value)) {
  // Unknown keys are errors, so that a typo never silently changes a run.
  for (auto&& [k, v] : t_) {
    const schema::Key* key = spec_.find(k.str());
    bool applies = key && (key->only_for.empty() || type_.empty() ||
                           std::find(key->only_for.begin(), key->only_for.end(), type_) != key->only_for.end());
    if (!applies) {
      std::string known;
      for (const auto& sk : spec_.keys)
        if (sk.only_for.empty() || type_.empty() ||
            std::find(sk.only_for.begin(), sk.only_for.end(), type_) != sk.only_for.end())
          known += (known.empty() ? "" : ", ") + sk.name;
      std::string why = key ? " does not apply to type \"" + type_ + "\"" : " is not a known key";
      throw InputError(at(file_, k.source()) + where_ + " key '" +
                       std::string(k.str()) + "'" + why + "; known keys here: " + known);
    }
  }
}

const schema::Key& TableReader::spec_of(std::string_view key) const {
  const schema::Key* k = spec_.find(key);
  if (!k) throw std::logic_error("schema has no key " + std::string(key) + " in " + spec_.path);
  return *k;
}

bool TableReader::has(std::string_view key) const { return t_.contains(key); }
const toml::node* TableReader::node(std::string_view key) const { return t_.get(key); }

int TableReader::line() const { return static_cast<int>(t_.source().begin.line); }
int TableReader::line(std::string_view key) const {
  const toml::node* n = t_.get(key);
  return n ? static_cast<int>(n->source().begin.line) : line();
}

void TableReader::fail(std::string_view key, const std::string& what) const {
  const toml::node* n = t_.get(key);
  std::string value = n ? " = " + show(*n) : "";
  throw InputError((n ? at(file_, n->source()) : at(file_, line(key))) + where_ + " " + std::string(key) + value + ": " +
                   what);
}
void TableReader::fail_table(const std::string& what) const {
  throw InputError(at(file_, line()) + where_ + ": " + what);
}

const toml::node* TableReader::default_node(const schema::Key& k) const {
  if (!k.has_default()) return nullptr;
  defaults_.push_back(toml::parse("v = " + k.default_));
  return defaults_.back().get("v");
}

void TableReader::check_range(const schema::Key& k, double v) const {
  if (!std::isfinite(v)) fail(k.name, "must be a finite number");
  if (!k.range.contains(v))
    fail(k.name, "out of range: must be " + k.range.describe() + (k.unit != "-" ? " " + k.unit : "") +
                     " (" + k.help + ")");
}

static std::string need(const schema::Key& k) {
  return "expected " + std::string(schema::type_name(k.type)) + (k.unit != "-" ? " in " + k.unit : "") +
         " (" + k.help + ")";
}

std::optional<double> TableReader::number_opt(std::string_view key) {
  const auto& k = spec_of(key);
  const toml::node* n = t_.get(key);
  if (!n) n = default_node(k);
  if (!n) {
    if (k.required()) fail_table("missing required key '" + k.name + "': " + need(k));
    return std::nullopt;
  }
  if (!n->is_number()) fail(key, "wrong type, " + need(k));
  double v = n->value<double>().value();
  check_range(k, v);
  out_.insert_or_assign(key, v);
  return v;
}

double TableReader::number(std::string_view key) {
  auto v = number_opt(key);
  if (!v) fail_table("missing key '" + std::string(key) + "': " + need(spec_of(key)));
  return *v;
}

std::int64_t TableReader::integer(std::string_view key) {
  const auto& k = spec_of(key);
  const toml::node* n = t_.get(key);
  if (!n) n = default_node(k);
  if (!n) fail_table("missing required key '" + k.name + "': " + need(k));
  if (!n->is_integer()) fail(key, "wrong type, " + need(k));
  std::int64_t v = n->as_integer()->get();
  check_range(k, static_cast<double>(v));
  out_.insert_or_assign(key, v);
  return v;
}

bool TableReader::boolean(std::string_view key) {
  const auto& k = spec_of(key);
  const toml::node* n = t_.get(key);
  if (!n) n = default_node(k);
  if (!n) fail_table("missing required key '" + k.name + "': " + need(k));
  if (!n->is_boolean()) fail(key, "wrong type, " + need(k) + ": write true or false");
  bool v = n->as_boolean()->get();
  out_.insert_or_assign(key, v);
  return v;
}

std::optional<std::string> TableReader::string_opt(std::string_view key) {
  const auto& k = spec_of(key);
  const toml::node* n = t_.get(key);
  if (!n) n = default_node(k);
  if (!n) {
    if (k.required()) fail_table("missing required key '" + k.name + "': " + need(k));
    return std::nullopt;
  }
  if (!n->is_string()) fail(key, "wrong type, " + need(k));
  std::string v = n->as_string()->get();
  if (!k.choices.empty() && std::find(k.choices.begin(), k.choices.end(), v) == k.choices.end()) {
    std::string c;
    for (const auto& ch : k.choices) c += (c.empty() ? "\"" : ", \"") + ch + "\"";
    fail(key, "not allowed: must be one of " + c);
  }
  out_.insert_or_assign(key, v);
  return v;
}

std::string TableReader::string(std::string_view key) {
  auto v = string_opt(key);
  if (!v) fail_table("missing key '" + std::string(key) + "'");
  return *v;
}

std::optional<std::vector<double>> TableReader::numbers_opt(std::string_view key, std::size_t count) {
  const auto& k = spec_of(key);
  const toml::node* n = t_.get(key);
  if (!n) n = default_node(k);
  if (!n) {
    if (k.required()) fail_table("missing required key '" + k.name + "': " + need(k));
    return std::nullopt;
  }
  const toml::array* a = n->as_array();
  if (!a) fail(key, "wrong type, " + need(k));
  if (count && a->size() != count)
    fail(key, "needs exactly " + std::to_string(count) + " numbers" +
                  (count == 2 ? " ([x, y])" : count == 3 ? " ([x, y, z])" : ""));
  if (!count && a->empty()) fail(key, "needs at least one number");
  std::vector<double> v;
  toml::array res;
  for (const auto& e : *a) {
    if (!e.is_number()) fail(key, "every element must be a number");
    double x = e.value<double>().value();
    if (!std::isfinite(x)) fail(key, "every element must be finite");
    v.push_back(x);
    res.push_back(x);
  }
  out_.insert_or_assign(key, std::move(res));
  return v;
}

std::vector<double> TableReader::numbers(std::string_view key, std::size_t count) {
  auto v = numbers_opt(key, count);
  if (!v) fail_table("missing key '" + std::string(key) + "'");
  return *v;
}

std::vector<std::int64_t> TableReader::integers(std::string_view key) {
  const auto& k = spec_of(key);
  const toml::node* n = t_.get(key);
  if (!n) n = default_node(k);
  if (!n) fail_table("missing required key '" + k.name + "': " + need(k));
  const toml::array* a = n->as_array();
  if (!a) fail(key, "wrong type, " + need(k));
  std::vector<std::int64_t> v;
  toml::array res;
  for (const auto& e : *a) {
    if (!e.is_integer()) fail(key, "every element must be an integer");
    v.push_back(e.as_integer()->get());
    res.push_back(v.back());
  }
  out_.insert_or_assign(key, std::move(res));
  return v;
}

std::vector<std::string> TableReader::strings(std::string_view key) {
  const auto& k = spec_of(key);
  const toml::node* n = t_.get(key);
  if (!n) n = default_node(k);
  if (!n) fail_table("missing required key '" + k.name + "': " + need(k));
  const toml::array* a = n->as_array();
  if (!a) fail(key, "wrong type, " + need(k));
  std::vector<std::string> v;
  toml::array res;
  for (const auto& e : *a) {
    if (!e.is_string()) fail(key, "every element must be a string");
    std::string s = e.as_string()->get();
    if (!k.choices.empty() && std::find(k.choices.begin(), k.choices.end(), s) == k.choices.end()) {
      std::string c;
      for (const auto& ch : k.choices) c += (c.empty() ? "\"" : ", \"") + ch + "\"";
      fail(key, "element \"" + s + "\" not allowed: each must be one of " + c);
    }
    v.push_back(s);
    res.push_back(s);
  }
  out_.insert_or_assign(key, std::move(res));
  return v;
}

const toml::table* TableReader::table(std::string_view key) const {
  const toml::node* n = t_.get(key);
  if (!n) return nullptr;
  if (!n->is_table()) fail(key, "wrong type, " + need(spec_of(key)));
  return n->as_table();
}

}  // namespace ibdem
