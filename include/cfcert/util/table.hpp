#pragma once
// Look-ups in the catalogue tables (models, parameters, principles): rows
// with an `id` and a `name`.
#include <stdexcept>
#include <string>
#include <string_view>

namespace cfcert {

template <class Table>
const typename Table::value_type* find_row_by_name(const Table& table, std::string_view name) {
  for (const auto& row : table)
    if (name == row.name) return &row;
  return nullptr;
}

// Throws std::logic_error: every id has a row.
template <class Table, class Id>
const typename Table::value_type& row_by_id(const Table& table, Id id, const char* what) {
  for (const auto& row : table)
    if (row.id == id) return row;
  throw std::logic_error(std::string(what) + ": unknown id");
}

}  // namespace cfcert
