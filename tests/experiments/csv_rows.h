#pragma once
// Test helper of test_experiments: a CSV log read back as text cells.

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace leash::experiments::test_support {

/// The CSV `file` as rows of cells, header first (no quoting: leash's logs hold none); empty when the
/// file cannot be read.
inline std::vector<std::vector<std::string>> csvRows(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells(1);
    for (char c : line) {
      if (c == ',') cells.emplace_back();
      else cells.back() += c;
    }
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace leash::experiments::test_support
