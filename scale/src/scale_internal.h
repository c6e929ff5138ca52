#pragma once
// Helpers shared by the scaling sources (scale_target.cc, scale.cc, scale_report.cc).

#include <cstdio>
#include <filesystem>
#include <string>

namespace manikin::scale {

// A number for messages and reports: 6 significant digits.
inline std::string FormatNumber(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// A number written into a deck: 9 significant digits, as the model generators write them.
inline std::string DeckNumber(double v) {
  if (v == 0) return "0";
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

// The file name of a path, without its directory.
inline std::string FileName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

}  // namespace manikin::scale
