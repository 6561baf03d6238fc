// Text files read with a size limit, and written whole or not at all (io/text_file.hpp).

#include "strapdown/errors.hpp"
#include "strapdown/io/text_file.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace strapdown::io {

std::string read_text_file(const std::string& path, std::size_t max_bytes, const TextFileKind& kind) {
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

void write_text_file(const std::string& path, const std::string& text) {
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
