#pragma once
/// @file io/text_file.hpp
/// Reading a whole input file with the checks every reader makes: it
/// exists, is a regular file (not a folder, a device or a pipe), is not
/// over a size limit, holds no NUL bytes; and writing an output file whole
/// or not at all.

#include "strapdown/errors.hpp"

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <system_error>
#include <unistd.h>

namespace strapdown::io {

/// What a kind of file is called in the messages of read_text_file.
struct TextFileKind {
  const char* name;       ///< "config file": "is a directory, not a <name>"
  const char* too_large;  ///< after "larger than N bytes"
  const char* format;     ///< "contains NUL bytes; not a <format> text file"
};

/// The whole of `path`; ConfigError (no position) when it is missing, a
/// folder or not a regular file, unreadable, larger than max_bytes or holds
/// a NUL byte. A leading UTF-8 byte-order mark is dropped.
inline std::string read_text_file(const std::string& path, std::size_t max_bytes, const TextFileKind& kind) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw ConfigError(path, 0, 0, "no such file");
  if (fs::is_directory(path, ec)) throw ConfigError(path, 0, 0, std::string("is a directory, not a ") + kind.name);
  // A device or a pipe could block or never end.
  if (!fs::is_regular_file(path, ec)) throw ConfigError(path, 0, 0, std::string("is not a regular file, not a ") + kind.name);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, 0, 0, "cannot open for reading");
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes)
      throw ConfigError(path, 0, 0, "larger than " + std::to_string(max_bytes) + " bytes" + kind.too_large);
  }
  // A UTF-8 byte-order mark (Windows tools write one) is not content.
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
  if (text.find('\0') != std::string::npos)
    throw ConfigError(path, 0, 0, std::string("contains NUL bytes; not a ") + kind.format + " text file");
  return text;
}

/// Calls f(row, number, last) for every line of `text`: the row without
/// its line break (a CR before the LF dropped too), numbers from 1, and
/// whether it is the last. A final line break ends the last line; it does
/// not start an empty one.
template <typename F>
void for_each_line(const std::string& text, F&& f) {
  std::size_t pos = 0;
  int number = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string row = text.substr(pos, end - pos);
    pos = end + 1;
    if (!row.empty() && row.back() == '\r') row.pop_back();
    f(row, ++number, pos >= text.size());
  }
}

/// Writes `text` to `path` through a temporary file in the same folder,
/// renamed over it when complete: an existing file is replaced only by a
/// whole one, never left half written. OutputError when it cannot be.
inline void write_text_file(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string tmpl = (dir / ("." + target.filename().string() + ".XXXXXX")).string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) throw OutputError(path + ": cannot create a file in " + dir.string());
  // mkstemp creates the file 0600 and the rename keeps that mode: give it
  // the mode any program's new file gets, 0666 less the user's umask.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  ::close(fd);
  {
    std::ofstream out(tmpl, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) {
      std::remove(tmpl.c_str());
      throw OutputError(path + ": write failed");
    }
  }
  std::error_code ec;
  fs::rename(tmpl, target, ec);
  if (ec) {
    std::remove(tmpl.c_str());
    throw OutputError(path + ": cannot replace: " + ec.message());
  }
}

}  // namespace strapdown::io
