#pragma once
// One line of a CSV file as cells: split at commas, carriage returns
// dropped (no quoting: cfcert's CSV inputs hold numbers and ids).
#include <string>
#include <vector>

namespace cfcert {

inline std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> cells(1);
  for (char c : line) {
    if (c == ',') cells.emplace_back();
    else if (c != '\r') cells.back() += c;
  }
  return cells;
}

}  // namespace cfcert
