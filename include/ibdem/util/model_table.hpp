#pragma once
// A table of interchangeable models (drag laws, contact laws): the
// alternatives of a std::variant, each a struct with a `name` (the scene's
// word) and a `help` line. The variant's list is the table: adding a model
// is adding its struct there. Resolved once at set-up; dispatched with
// std::visit outside the hot loops.
#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace ibdem {

template <typename Variant>
struct ModelRow {
  const char* name;
  const char* help;
  Variant model;
};

template <typename Variant>
using ModelRows = std::array<ModelRow<Variant>, std::variant_size_v<Variant>>;

// Every row, in the variant's order (the order --help-scene lists them).
template <typename Variant>
const ModelRows<Variant>& model_rows() {
  static const ModelRows<Variant> rows = []<std::size_t... I>(std::index_sequence<I...>) {
    return ModelRows<Variant>{{ModelRow<Variant>{std::variant_alternative_t<I, Variant>::name,
                                                 std::variant_alternative_t<I, Variant>::help,
                                                 std::variant_alternative_t<I, Variant>{}}...}};
  }(std::make_index_sequence<std::variant_size_v<Variant>>{});
  return rows;
}

// The row of that name; nullptr if none.
template <typename Variant>
const ModelRow<Variant>* find_model(std::string_view name) {
  for (const auto& r : model_rows<Variant>())
    if (name == r.name) return &r;
  return nullptr;
}

template <typename Variant>
const char* model_name(const Variant& m) {
  return std::visit([](const auto& x) { return std::decay_t<decltype(x)>::name; }, m);
}

// A choice that is a setting rather than a law (an enum, not a variant):
// its rows name it for the scene and --help-scene the same way.
template <typename Enum>
struct ChoiceRow {
  const char* name;
  Enum model;
  const char* help;
};

// The choice of that name (the schema has already refused any other).
template <typename Enum>
Enum choice_named(const std::vector<ChoiceRow<Enum>>& rows, std::string_view name) {
  for (const auto& r : rows)
    if (name == r.name) return r.model;
  throw std::logic_error("choice_named: \"" + std::string(name) + "\" is not in its table");
}

}  // namespace ibdem
