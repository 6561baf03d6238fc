// The Monte Carlo's samples file, written, read and merged (io/samples.hpp).

#include "csv_cells.hpp"

#include "strapdown/errors.hpp"
#include "strapdown/io/format.hpp"
#include "strapdown/io/samples.hpp"
#include "strapdown/io/text_file.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

namespace strapdown::io {

std::string hex64(std::uint64_t x) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(x));
  return buf;
}

const char* frame_name(Frame f) { return f == Frame::local ? "local" : "inertial"; }

std::string sample_run_line(const SampleRun& r) {
  return "# strapdown_samples version=" + r.version + " seed=" + std::to_string(r.seed) +
         " step_s=" + format_number(r.step_s) + " frame=" + frame_name(r.frame) + " fingerprint=" + hex64(r.fingerprint);
}

std::string monte_carlo_samples_csv(const std::vector<MonteCarloSample>& samples, const SampleRun& run,
                                    std::uint64_t first) {
  std::string out = sample_run_line(run) + "\n" + samples_header(run.frame) + "\n";
  for (std::size_t i = 0; i < samples.size(); ++i) {
    out += std::to_string(first + i);
    detail::error_cells(out, samples[i], run.frame);
    out += '\n';
  }
  return out;
}

std::vector<std::size_t> sample_columns(Frame frame) {
  std::vector<std::size_t> out;
  for (std::size_t c = 0; c < column_count; ++c)
    if (has_column(c, frame, ColumnSet::all)) out.push_back(c);
  return out;
}

MonteCarloSample as_read_back(MonteCarloSample s, Frame frame) {
  for (std::size_t c : sample_columns(frame)) {
    double& x = column_ref(s, c);
    x = (x / columns()[c].si_per_unit) * columns()[c].si_per_unit;
  }
  return s;
}

namespace {

/// The first line of a samples file: its run (SampleRun's fields as
/// key=value), at line 1 of `name`.
SampleRun read_run_line(const std::string& row, const std::string& name) {
  const std::string run_prefix = "# strapdown_samples ";
  SampleRun run;
  if (row.compare(0, run_prefix.size(), run_prefix) != 0)
    throw ConfigError(name, 1, 1, "the first line must be '" + run_prefix + "version=... seed=... step_s=... "
                                  "frame=... fingerprint=...', as a Monte Carlo's samples file begins");
  bool have[5] = {};
  std::size_t b = run_prefix.size();
  while (b < row.size()) {
    std::size_t e = row.find(' ', b);
    if (e == std::string::npos) e = row.size();
    const std::string token = row.substr(b, e - b);
    const std::size_t eq = token.find('=');
    const std::string key = token.substr(0, eq), value = eq == std::string::npos ? "" : token.substr(eq + 1);
    const int col = int(b) + 1;
    const auto bad = [&](const std::string& what) {
      return ConfigError(name, 1, col, "'" + key + "' must be " + what + ", not '" + value + "'");
    };
    char* stop = nullptr;
    if (key == "version") {
      run.version = value;
      have[0] = true;
    } else if (key == "seed") {
      if (value.empty() || value.find_first_not_of("0123456789") != std::string::npos) throw bad("a whole number");
      run.seed = std::strtoull(value.c_str(), nullptr, 10);
      have[1] = true;
    } else if (key == "step_s") {
      run.step_s = detail::number_cell(value, key, name, 1, col);
      have[2] = true;
    } else if (key == "frame") {
      if (value != "local" && value != "inertial") throw bad("local or inertial");
      run.frame = value == "local" ? Frame::local : Frame::inertial;
      have[3] = true;
    } else if (key == "fingerprint") {
      run.fingerprint = std::strtoull(value.c_str(), &stop, 16);
      if (value.size() != 16 || *stop != '\0') throw bad("16 hex digits");
      have[4] = true;
    } else {
      throw ConfigError(name, 1, col, "unknown key '" + key + "' (version, seed, step_s, frame, fingerprint)");
    }
    b = e + 1;
  }
  const char* keys[5] = {"version", "seed", "step_s", "frame", "fingerprint"};
  for (int k = 0; k < 5; ++k)
    if (!have[k]) throw ConfigError(name, 1, int(row.size()) + 1, std::string("the first line has no '") + keys[k] + "='");
  return run;
}

}  // namespace

SamplesFile parse_samples_csv(const std::string& text, const std::string& name) {
  SamplesFile out;
  out.name = name;
  std::vector<std::string> cells, head;
  std::vector<int> at;
  std::vector<std::size_t> column;  // the ErrorColumns column of each cell after the index
  int line = 0;
  for_each_line(text, [&](const std::string& row, int number, bool last) {
    line = number;
    if (number == 1) {
      out.run = read_run_line(row, name);
      return;
    }
    if (number == 2) {
      const std::string expected = samples_header(out.run.frame);
      if (row != expected)
        throw ConfigError(name, 2, 1, "the header must be '" + expected + "' (frame " + frame_name(out.run.frame) + ")");
      detail::split_row(row, head, at);
      column = sample_columns(out.run.frame);
      return;
    }
    if (row.empty() && last) return;  // an empty line at the end
    detail::split_row(row, cells, at);
    if (cells.size() != head.size())
      throw ConfigError(name, number, 1, "the row has " + std::to_string(cells.size()) + " cells, the header " +
                                             std::to_string(head.size()));
    if (cells[0].empty() || cells[0].find_first_not_of("0123456789") != std::string::npos || cells[0].size() > 19)
      throw ConfigError(name, number, 1, "'sample' must be a whole number, not '" + cells[0] + "'");
    MonteCarloSample s;
    for (std::size_t k = 0; k < column.size(); ++k)
      column_ref(s, column[k]) =
          detail::number_cell(cells[k + 1], head[k + 1], name, number, at[k + 1]) * columns()[column[k]].si_per_unit;
    out.index.push_back(std::strtoull(cells[0].c_str(), nullptr, 10));
    out.line.push_back(number);
    out.samples.push_back(s);
  });
  if (line < 2) throw ConfigError(name, line, 0, "no header: not a Monte Carlo's samples file");
  return out;
}

SamplesFile read_samples_csv(const std::string& path) {
  return parse_samples_csv(read_text_file(path, max_samples_bytes, {"samples file", ", the limit for a samples file", "CSV"}),
                           path);
}

std::vector<MonteCarloSample> merge_samples(const std::vector<SamplesFile>& files, const SampleRun& expect) {
  struct At {
    std::uint64_t index;
    std::size_t file, row;
  };
  std::vector<At> all;
  for (std::size_t f = 0; f < files.size(); ++f) {
    const SamplesFile& x = files[f];
    const auto differs = [&](const std::string& what, const std::string& theirs, const std::string& ours) {
      return ConfigError(x.name, 1, 1, "drawn with " + what + " " + theirs + ", this run's is " + ours +
                                           ": not a shard of the same Monte Carlo");
    };
    if (x.run.version != expect.version) throw differs("strapdown version", x.run.version, expect.version);
    if (x.run.seed != expect.seed)
      throw differs("seed", std::to_string(x.run.seed), std::to_string(expect.seed));
    if (x.run.step_s != expect.step_s)
      throw differs("step_s", format_number(x.run.step_s), format_number(expect.step_s) + " (the step asked for, or the config's)");
    if (x.run.frame != expect.frame)
      throw differs("frame", frame_name(x.run.frame), frame_name(expect.frame));
    if (x.run.fingerprint != expect.fingerprint)
      throw differs("fingerprint", hex64(x.run.fingerprint),
                    hex64(expect.fingerprint) + " (another nominal or instrument package)");
    for (std::size_t r = 0; r < x.index.size(); ++r) all.push_back({x.index[r], f, r});
  }
  std::stable_sort(all.begin(), all.end(), [](const At& a, const At& b) { return a.index < b.index; });
  const auto where = [&](const At& a) { return files[a.file].name + ":" + std::to_string(files[a.file].line[a.row]); };
  std::vector<MonteCarloSample> out;
  out.reserve(all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    const At& a = all[i];
    const SamplesFile& x = files[a.file];
    if (i > 0 && all[i - 1].index == a.index)
      throw ConfigError(x.name, x.line[a.row], 1, "sample " + std::to_string(a.index) + " is given twice (also at " +
                                                      where(all[i - 1]) + ")");
    if (a.index != i)
      throw ConfigError(x.name, x.line[a.row], 1,
                        "samples " + std::to_string(i) + " to " + std::to_string(a.index - 1) +
                            " are missing: no file given has them (the samples must be 0 to N-1, each once)");
    out.push_back(x.samples[a.row]);
  }
  if (out.empty()) throw ConfigError(files.empty() ? std::string() : files[0].name, 0, 0, "no samples in the files given");
  return out;
}

}  // namespace strapdown::io
