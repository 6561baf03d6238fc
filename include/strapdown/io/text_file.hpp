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

/// The whole of `path`, a leading UTF-8 byte-order mark dropped.
/// @param kind what the messages call the file
/// @throws ConfigError (no position) when it is missing, a folder or not a
/// regular file, unreadable, larger than max_bytes or holds a NUL byte
std::string read_text_file(const std::string& path, std::size_t max_bytes, const TextFileKind& kind);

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
/// whole one, never left half written.
/// @throws OutputError when it cannot be
void write_text_file(const std::string& path, const std::string& text);

}  // namespace strapdown::io
