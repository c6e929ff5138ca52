#pragma once
// Private helpers of the text output readers (time histories, JNTPOS).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace manikin::output {

// A text split into lines without their end of line (LF or CR LF). `partial_last` is true
// when the text does not end with LF: then the last line is one the writer may not have
// finished. Line i (0-based) is line i + 1 of the file. A UTF-8 byte-order mark is skipped.
struct Lines {
  std::vector<std::string_view> lines;
  bool partial_last = false;
};
Lines SplitLines(std::string_view text);

// Room WriteRoundTrip needs at `p` [characters]: it may write past the end of its text.
constexpr int kRoundTripRoom = 48;
// Writes the shortest decimal text that reads back as exactly `x`, the same characters as
// std::to_chars(p, p + kRoundTripRoom, x) (round_trip.cc), and returns the end of the text.
char* WriteRoundTrip(char* p, double x);

// Reads a whole file; nullopt and `why` ("cannot open: No such file or directory") on failure.
std::optional<std::string> ReadFile(const std::string& path, std::string& why);

}  // namespace manikin::output
