#pragma once
// Typed, validated access to one TOML table against its schema spec.
// Internal to the loader. Every value read (or defaulted) is copied into
// `out`, which becomes the resolved scene.
#include <toml++/toml.h>

#include <optional>
#include <string>
#include <vector>

#include "ibdem/scene/schema.hpp"

namespace ibdem {

class TableReader {
 public:
  // `where` names the table in messages: "[materials.glass]", "[[particles]] #2".
  // `type_value` selects the keys marked only_for (probe type, boundary type, ...).
  TableReader(const toml::table& t, const schema::TableSpec& spec, std::string file,
              std::string where, toml::table& out, std::string type_value = "");

  bool has(std::string_view key) const;
  const toml::node* node(std::string_view key) const;

  double number(std::string_view key);
  std::optional<double> number_opt(std::string_view key);
  std::int64_t integer(std::string_view key);
  bool boolean(std::string_view key);
  std::string string(std::string_view key);
  std::optional<std::string> string_opt(std::string_view key);
  // n = 0: any length >= 1.
  std::vector<double> numbers(std::string_view key, std::size_t n);
  std::optional<std::vector<double>> numbers_opt(std::string_view key, std::size_t n);
  std::vector<std::int64_t> integers(std::string_view key);
  std::vector<std::string> strings(std::string_view key);
  // A sub-table (inline or not) with its own spec; nullptr when absent.
  const toml::table* table(std::string_view key) const;

  // Records a value that the caller resolved itself (union keys).
  template <typename V>
  void record(std::string_view key, V&& v) { out_.insert_or_assign(key, std::forward<V>(v)); }

  int line() const;
  int line(std::string_view key) const;
  [[noreturn]] void fail(std::string_view key, const std::string& what) const;
  [[noreturn]] void fail_table(const std::string& what) const;
  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }

 private:
  const schema::Key& spec_of(std::string_view key) const;
  void check_range(const schema::Key& k, double v) const;
  const toml::node* default_node(const schema::Key& k) const;

  const toml::table& t_;
  const schema::TableSpec& spec_;
  std::string file_, where_;
  toml::table& out_;
  std::string type_;
  mutable std::vector<toml::table> defaults_;  // parsed default values
};

// "file:line: " prefix.
std::string at(const std::string& file, int line);
// The same for a node's source; a value set by `--set KEY=VALUE` (whose
// source path is that option) gives "file: --set KEY=VALUE: ".
std::string at(const std::string& file, const toml::source_region& src);

}  // namespace ibdem
