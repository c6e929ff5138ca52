#pragma once
// What the run output formats share (docs/file-formats.md): numbers printed so that they
// read back to the same double, and an output file that is written from the start through
// a large buffer and flushed on request, so that a run that stops early leaves every
// flushed byte readable.

#include <cstddef>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace manikin {

// Appends the shortest decimal text that reads back as exactly `x` (std::to_chars):
// `0.1`, `1e-300`, `-0`, `5e-324`, `1.7976931348623157e+308`, `inf`, `-inf`, `nan`.
void AppendRoundTrip(std::string& out, double x);
std::string FormatRoundTrip(double x);

// Parses one number token as AppendRoundTrip and printf's `%.17g` write it: an optional
// sign, decimal or exponent form, `inf`, `infinity` or `nan` in any case; nothing may
// follow. nullopt when the token is not such a number or lies outside the double range.
std::optional<double> ParseRoundTrip(std::string_view token);

// An output file written from its start through a buffer of kBufferSize bytes: what a Write
// without flush leaves in the buffer reaches the operating system when the buffer fills
// (one write of the whole buffer), at the next flush or at Close. The first write error is
// sticky: every later call returns the same message.
class OutputFile {
 public:
  static constexpr std::size_t kBufferSize = 64 * 1024;  // [byte]

  OutputFile() = default;
  ~OutputFile();  // closes the file
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  OutputFile(OutputFile&& o) noexcept;
  OutputFile& operator=(OutputFile&& o) noexcept;

  // Creates or truncates `path`. "" on success, else what failed.
  std::string Open(const std::string& path);
  // Writes `text` and, when `flush` is true, hands everything written so far to the
  // operating system (fflush), where it survives the end of the process.
  std::string Write(std::string_view text, bool flush);
  // Hands everything written so far to the operating system; "" or the sticky error.
  std::string Flush();
  // Flushes and closes; "" when every write succeeded. Nothing happens when not open.
  std::string Close();

  bool is_open() const { return file_ != nullptr; }
  const std::string& path() const { return path_; }

 private:
  std::FILE* file_ = nullptr;
  std::unique_ptr<char[]> buffer_;  // file_'s stdio buffer (kBufferSize), allocated by Open
  std::string path_;
  std::string error_;
};

}  // namespace manikin
