#pragma once
// The scene schema: every table and key a scene file may hold, with its
// type, unit, default, range and meaning, declared once (schema.cpp). The
// loader validates against it; `ibdem --help-scene` prints it.
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace ibdem::schema {

enum class Type {
  Number,        // a float or an integer
  Integer,
  Boolean,
  String,        // with `choices` when only some strings are allowed
  NumberArray,   // [x, y] or [x, y, z]
  IntegerArray,
  StringArray,
  Table,         // an inline or standard table described by `sub`
  NumberOrString,  // e.g. time_step = "auto" | 1e-8
  NumberOrTable,   // e.g. diameter = 1e-4 | { mean, std }
  StringOrTable,   // e.g. motion = "fixed" | { type = ..., ... }
};

std::string_view type_name(Type t);

inline constexpr double kInf = std::numeric_limits<double>::infinity();

struct Range {
  double min = -kInf, max = kInf;
  bool min_open = false, max_open = false;  // open: the bound itself is not allowed
  bool contains(double v) const;
  std::string describe() const;  // "> 0", "in [0, 1]", ...
};

struct Key {
  std::string name;
  Type type;
  std::string unit;       // SI unit, "-" for dimensionless
  std::string default_;   // TOML text of the default; "" = required; "none" = optional, no default
  Range range{};
  std::vector<std::string> choices{};  // allowed strings (Type::String, and the string of unions)
  std::string help{};
  std::string sub{};                   // path of the TableSpec for table-valued keys
  std::vector<std::string> only_for{}; // keys that exist only for these values of the table's "type"
  std::vector<std::string> choice_help{};  // what each choice means (model tables: the row's help)
  bool required() const { return default_.empty(); }
  bool has_default() const { return !default_.empty() && default_ != "none"; }
};

struct TableSpec {
  std::string path;  // "scene", "materials.*", "particles[]", "particles[].diameter", ...
  std::string help;
  std::vector<Key> keys;
  const Key* find(std::string_view name) const;
};

// All table specs, in the order a scene file usually has them.
const std::vector<TableSpec>& tables();
const TableSpec& table(std::string_view path);

// The schema as Markdown (for `ibdem --help-scene` and docs/scene-reference.md).
std::string describe();
// One table and the tables inside it (`ibdem --help-scene gas`: [gas],
// [gas.boundaries], ...); brackets are optional. Throws InputError, listing
// the tables, for a name that is none.
std::string describe(std::string_view table);

}  // namespace ibdem::schema
