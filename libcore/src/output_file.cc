#include "manikin/core/output_file.h"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <utility>

#include "output_text.h"

namespace manikin {

void AppendRoundTrip(std::string& out, double x) {
  char buf[output::kRoundTripRoom];  // the text itself has at most 24 characters
  out.append(buf, output::WriteRoundTrip(buf, x));
}

std::string FormatRoundTrip(double x) {
  std::string s;
  AppendRoundTrip(s, x);
  return s;
}

std::optional<double> ParseRoundTrip(std::string_view token) {
  // std::from_chars takes no leading '+'; it is allowed here (other programs write it).
  if (!token.empty() && token[0] == '+') {
    token.remove_prefix(1);
    if (!token.empty() && (token[0] == '+' || token[0] == '-')) return std::nullopt;
  }
  if (token.empty()) return std::nullopt;
  double x = 0;
  const std::from_chars_result r = std::from_chars(token.data(), token.data() + token.size(), x);
  if (r.ec != std::errc() || r.ptr != token.data() + token.size()) return std::nullopt;
  return x;
}

OutputFile::~OutputFile() { Close(); }

OutputFile::OutputFile(OutputFile&& o) noexcept
    : file_(std::exchange(o.file_, nullptr)),
      buffer_(std::move(o.buffer_)),
      path_(std::move(o.path_)),
      error_(std::move(o.error_)) {}

OutputFile& OutputFile::operator=(OutputFile&& o) noexcept {
  if (this != &o) {
    Close();
    file_ = std::exchange(o.file_, nullptr);
    buffer_ = std::move(o.buffer_);
    path_ = std::move(o.path_);
    error_ = std::move(o.error_);
  }
  return *this;
}

std::string OutputFile::Open(const std::string& path) {
  Close();
  path_ = path;
  error_.clear();
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    error_ = "cannot create " + path + ": " + std::strerror(errno);
    return error_;
  }
  // One large buffer (stdio's own is a page): a file of many short rows reaches the
  // operating system in a few large writes. Kept across reopening.
  if (!buffer_) buffer_ = std::make_unique<char[]>(kBufferSize);
  std::setvbuf(file_, buffer_.get(), _IOFBF, kBufferSize);
  return error_;
}

std::string OutputFile::Write(std::string_view text, bool flush) {
  if (!error_.empty()) return error_;
  // fwrite's buffer must not be null even for no bytes (an empty view's data() may be).
  if ((!text.empty() && std::fwrite(text.data(), 1, text.size(), file_) != text.size()) ||
      (flush && std::fflush(file_) != 0)) {
    error_ = "cannot write " + path_ + ": " + std::strerror(errno);
  }
  return error_;
}

std::string OutputFile::Flush() { return Write({}, true); }

std::string OutputFile::Close() {
  if (file_ != nullptr) {
    if (std::fclose(file_) != 0 && error_.empty()) {
      error_ = "cannot write " + path_ + ": " + std::strerror(errno);
    }
    file_ = nullptr;
  }
  return error_;
}

namespace output {

Lines SplitLines(std::string_view text) {
  Lines out;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  size_t start = 0;
  while (start < text.size()) {
    const size_t nl = text.find('\n', start);
    const size_t end = nl == std::string_view::npos ? text.size() : nl;
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    out.lines.push_back(line);
    if (nl == std::string_view::npos) {
      out.partial_last = true;
      break;
    }
    start = nl + 1;
  }
  return out;
}

std::optional<std::string> ReadFile(const std::string& path, std::string& why) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    why = "cannot open: it is a directory";
    return std::nullopt;
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    why = std::string("cannot open: ") + std::strerror(errno);
    return std::nullopt;
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) {
    why = "cannot read the file";
    return std::nullopt;
  }
  return std::move(ss).str();
}

}  // namespace output
}  // namespace manikin
