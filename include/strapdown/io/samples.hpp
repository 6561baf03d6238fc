#pragma once
/// @file io/samples.hpp
/// The Monte Carlo's samples file, written by `--samples-out` and read back
/// by `--samples-in`, so that shards of one sequence (`--sample-range`),
/// flown anywhere, make the table of one run.
///
/// Its first line says which run drew the samples:
///   # strapdown_samples version=0.1.0 seed=1 step_s=0.01 frame=local fingerprint=89ab...
/// (fingerprint: monte_carlo_fingerprint, 16 hex digits); then the header
/// `sample,` + the error columns, then one row per sample, its index in
/// the seed's sequence first. The table's RMS is taken over the samples as
/// this file holds them (each SI value divided by its column's unit, then
/// multiplied back: as_read_back), so a table from saved samples is the
/// table of the run to the bit.

#include "strapdown/analysis/monte_carlo.hpp"
#include "strapdown/io/csv.hpp"
#include "strapdown/io/text_file.hpp"
#include "strapdown/io/trajectory_csv.hpp"
#include "strapdown/version.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

namespace strapdown::io {

/// Largest samples file accepted, bytes: 10^6 samples of the local frame's
/// eleven columns take about 250 MB.
constexpr std::size_t max_samples_bytes = std::size_t(512) << 20;

/// The run that drew a file's samples (its first line).
struct SampleRun {
  std::string version = strapdown::version;
  std::uint64_t seed = 1;
  double step_s = 0;
  Frame frame = Frame::local;
  std::uint64_t fingerprint = 0;  ///< monte_carlo_fingerprint
};

/// x as 16 hex digits.
std::string hex64(std::uint64_t x);

const char* frame_name(Frame f);

/// The file's first line, without its line break.
std::string sample_run_line(const SampleRun& r);

/// A samples file: samples first, first + 1, ... of `run`, signed (the
/// CLI's --samples-out).
std::string monte_carlo_samples_csv(const std::vector<MonteCarloSample>& samples, const SampleRun& run,
                                    std::uint64_t first = 0);

/// The error columns (ErrorColumns indices) a samples file of `frame`
/// holds after `sample`, in order.
std::vector<std::size_t> sample_columns(Frame frame);

/// A sample as its file gives it back: each column of `frame` divided by
/// its unit, as written (the shortest text that reads back exactly), and
/// multiplied by it again.
MonteCarloSample as_read_back(MonteCarloSample s, Frame frame);

/// A samples file read back.
struct SamplesFile {
  std::string name;
  SampleRun run;
  std::vector<std::uint64_t> index;
  std::vector<int> line;
  std::vector<MonteCarloSample> samples;
};

/// Parses samples text.
/// @param name what messages call it
/// @throws ConfigError at file:line:column of a malformed run line,
/// header or cell
SamplesFile parse_samples_csv(const std::string& text, const std::string& name);

/// The samples file at `path` (at most max_samples_bytes).
/// @throws ConfigError as read_text_file and parse_samples_csv do
SamplesFile read_samples_csv(const std::string& path);

/// The samples of `files` in index order, which must be samples 0 to N - 1
/// of `expect`'s run, each once: every file of that version, seed, step,
/// frame and fingerprint.
/// @throws ConfigError naming the file (and the line) that breaks it
std::vector<MonteCarloSample> merge_samples(const std::vector<SamplesFile>& files, const SampleRun& expect);

}  // namespace strapdown::io
