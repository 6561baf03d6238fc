// strapdown_budget: the command-line front end. Parse flags, load the config,
// call the library through its table registry (strapdown/io/tables.hpp),
// write one CSV table. No physics here. Its code is in namespace
// strapdown_budget, run() its main: tests/test_cli.cpp compiles it into the
// tests with STRAPDOWN_CLI_NO_MAIN for the sanitizer pass (docs/testing.md).

#include "strapdown/io/config.hpp"
#include "strapdown/io/tables.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <unistd.h>

namespace strapdown_budget {
namespace {

namespace io = strapdown::io;
constexpr const char* program = "strapdown_budget";

/// Exit statuses (documented in --help and the README).
enum Exit : int { ok = 0, usage_error = 2, config_error = 3, numerical_error = 4, output_error = 5 };

struct Options {
  io::TableRequest request;
  std::optional<strapdown::Frame> frame;
  std::string output;
  std::string samples_out;
  std::string config;
  bool check = false;
};

[[noreturn]] void die(int status, const std::string& message) {
  std::cerr << program << ": " << message << "\n";
  std::exit(status);
}

[[noreturn]] void usage_failure(const std::string& message) {
  std::cerr << program << ": " << message << "\n"
            << "try '" << program << " --help'\n";
  std::exit(usage_error);
}

std::uint64_t whole_number(const std::string& flag, const std::string& v, std::uint64_t min) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long x = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || v[0] == '-' || *end != '\0' || errno == ERANGE || x < min)
    usage_failure(flag + " needs a whole number >= " + std::to_string(min) + ", not '" + v + "'");
  return x;
}

double positive_seconds(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  const double s = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !(s > 0) || !std::isfinite(s))
    usage_failure(flag + " needs a positive number of seconds, not '" + v + "'");
  return s;
}

/// Progress on stderr, only once a run has taken more than a second.
strapdown::Progress progress_reporter(const std::string& what) {
  const auto start = std::chrono::steady_clock::now();
  const bool tty = ::isatty(2);
  return [=](std::size_t done, std::size_t total) {
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    if (elapsed.count() < 1.0) return;
    if (tty) {  // one line, rewritten in place
      std::cerr << "\r" << program << ": " << what << " " << done << "/" << total << std::flush;
      if (done == total) std::cerr << "\n";
    } else if (done == total) {  // a log gets one line
      std::cerr << program << ": " << what << " " << done << "/" << total << " in " << elapsed.count() << " s\n";
    }
  };
}

/// The tables that take `option`, from the registry: "a, b and c".
std::string tables_taking(unsigned option) {
  std::vector<std::string> names;
  for (const io::TableInfo& t : io::tables())
    if (t.options & option) names.push_back(t.name);
  std::string s;
  for (std::size_t k = 0; k < names.size(); ++k)
    s += (k == 0 ? "" : k + 1 == names.size() ? " and " : ", ") + names[k];
  return s;
}

/// `words` broken into lines of at most `width` characters, each after
/// the first indented by `indent` spaces.
std::string wrap(const std::string& words, std::size_t width, std::size_t indent) {
  std::istringstream in(words);
  std::string word, out, line;
  while (in >> word) {
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      out += line + "\n" + std::string(indent, ' ');
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  return out + line;
}

/// --table's help: every table of the registry with its help lines.
std::string table_help() {
  std::string s = "the table to write:";
  for (const io::TableInfo& t : io::tables()) {
    std::string help = t.help, pad = std::string(13 - t.name.size(), ' ');
    for (std::size_t at = 0; (at = help.find('\n', at)) != std::string::npos; at += 14) help.insert(at + 1, 13, ' ');
    s += "\n" + t.name + pad + help;
  }
  return s;
}

Options parse_args(int argc, char** argv) {
  Options o;
  std::string integrator, step, every, samples, seed, threads, frame, sample_range, aiding;
  CLI::App app("Linear error budget of a strapdown inertial package at orbit injection\n"
               "(NAL TM-225, the error-matrix method). Writes one CSV table to stdout or FILE.",
               program);
  app.get_formatter()->column_width(20);
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // a repeated flag: the last wins
  app.set_version_flag("--version", std::string(program) + " " + strapdown::version);
  std::vector<std::string> names;
  for (const io::TableInfo& t : io::tables()) names.push_back(t.name);
  const auto one_of = [](std::vector<std::string> allowed, std::string what) {
    return [=](const std::string& v) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      return std::find(allowed.begin(), allowed.end(), v) != allowed.end()
                 ? std::string()
                 : "unknown " + what + " '" + v + "' (" + list + ")";
    };
  };
  app.add_option("--table", o.request.table, table_help())->type_name("T")->check(one_of(names, "table"));
  app.add_option("--integrator", integrator,
                 "rk4    fixed-step RK4 (default unless the config says cvode)\n"
                 "cvode  SUNDIALS CVODE, Adams, integration.rtol/atol of the\n"
                 "       config (default 1e-10, 1e-12)")
      ->type_name("I")
      ->check(one_of({"rk4", "cvode"}, "integrator"));
  app.add_option("--step", step,
                 "RK4 step in seconds (default: the config's, else 0.01); a\n"
                 "step that would cross an event is shortened to end on it")
      ->type_name("S");
  app.add_option("--frame", frame,
                 "local     error components vertical, horizontal, cross-track\n"
                 "          at the nominal injection state, and the orbit\n"
                 "          columns dH, E, da, de, dplane (default)\n"
                 "inertial  " + wrap("components on the inertial axes (dVx..dRz), no orbit columns; for " +
                                         tables_taking(io::frame_option), 50, 10))
      ->type_name("F")
      ->check(one_of({"local", "inertial"}, "frame"));
  app.add_option("--samples", samples, "monte-carlo: number of samples (default 1000)")->type_name("N");
  app.add_option("--seed", seed,
                 "monte-carlo: seed of the random streams (default 1); the\n"
                 "result is the same for a seed whatever the thread count")
      ->type_name("S");
  app.add_option("--samples-out", o.samples_out,
                 "monte-carlo: also write every sample's errors to F (CSV,\n"
                 "its first line the run: seed, step, a fingerprint)")
      ->type_name("F");
  app.add_option("--sample-range", sample_range,
                 "monte-carlo: fly samples A to B-1 of the seed's sequence\n"
                 "(a shard, instead of --samples)")
      ->type_name("A:B");
  app.add_option("--samples-in", o.request.settings.samples_in,
                 "monte-carlo: no flights; the table of the samples in F\n"
                 "(repeatable: shards of --sample-range, together samples\n"
                 "0 to N-1 of this config, seed and step)")
      ->type_name("F");
  app.add_option("--threads", threads, tables_taking(io::threads_option) + ": threads (default: all cores)")
      ->type_name("T");
  app.add_option("--every", every,
                 "history, trajectory: interval in seconds (default 10 for\n"
                 "history, 0.1 for trajectory), whole RK4 steps")
      ->type_name("S");
  app.add_option("--aiding", aiding,
                 "on   use the config's `aiding` (the default): the aided\n"
                 "     filter (requirements and validation refuse it)\n"
                 "off  fly the config unaided, as if it had no `aiding`")
      ->type_name("A")
      ->check(one_of({"on", "off"}, "aiding"));
  app.add_option("-o,--output", o.output, "write the table to FILE (created only on success)")->type_name("FILE");
  app.add_flag("--check", o.check, "validate CONFIG and print a one-line summary; no integration");
  app.add_option("config", o.config, "the YAML config")->type_name("CONFIG.yaml")->required();
  app.footer("Exit status: 0 success, 2 usage error, 3 config error, 4 numerical failure\n"
             "(non-finite state, trajectory below the surface), 5 cannot write the output.\n"
             "On any failure nothing is written to stdout and FILE is left untouched.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    std::exit(ok);
  } catch (const CLI::CallForVersion&) {
    std::cout << app.version() << "\n";
    std::exit(ok);
  } catch (const CLI::ParseError& e) {
    usage_failure(e.what());
  }
  if (!integrator.empty()) o.request.integrator = integrator;
  if (o.request.integrator == "cvode" && !io::cvode_available())
    usage_failure("integrator 'cvode' is not available: this build has no SUNDIALS");
  if (!step.empty()) o.request.step_s = positive_seconds("--step", step);
  if (!every.empty()) o.request.settings.every_s = positive_seconds("--every", every);
  if (!samples.empty()) o.request.settings.samples = std::size_t(whole_number("--samples", samples, 1));
  if (!seed.empty()) o.request.settings.seed = whole_number("--seed", seed, 0);
  if (!threads.empty()) o.request.settings.threads = unsigned(whole_number("--threads", threads, 1));
  if (!frame.empty()) o.frame = frame == "local" ? strapdown::Frame::local : strapdown::Frame::inertial;
  o.request.settings.aiding = aiding != "off";
  const io::TableInfo table = *io::find_table(o.request.table);
  if (!sample_range.empty()) {
    const std::size_t colon = sample_range.find(':');
    if (colon == std::string::npos) usage_failure("--sample-range: '" + sample_range + "' is not A:B");
    const std::uint64_t a = whole_number("--sample-range", sample_range.substr(0, colon), 0),
                        b = whole_number("--sample-range", sample_range.substr(colon + 1), 1);
    if (b <= a) usage_failure("--sample-range: " + sample_range + " is empty (B must be above A)");
    o.request.settings.sample_range = {a, b};
  }
  const io::TableSettings& set = o.request.settings;
  for (const auto& [given, flag] : {std::pair{!o.samples_out.empty(), "--samples-out"},
                                    std::pair{bool(set.sample_range), "--sample-range"},
                                    std::pair{!set.samples_in.empty(), "--samples-in"}})
    if (given && !(table.options & io::samples_option))
      usage_failure(std::string(flag) + " needs --table " + tables_taking(io::samples_option));
  if (set.sample_range && !samples.empty()) usage_failure("--sample-range and --samples: give one");
  if (!set.samples_in.empty() && (set.sample_range || !samples.empty() || !o.samples_out.empty()))
    usage_failure("--samples-in builds the table from saved samples: no --samples, --sample-range or --samples-out");
  if (o.frame && !(table.options & io::frame_option))
    usage_failure("--frame applies to " + tables_taking(io::frame_option) + ", not to --table " + o.request.table);
  o.request.settings.frame = o.frame.value_or(strapdown::Frame::local);
  o.request.settings.want_samples = !o.samples_out.empty();
  o.request.settings.progress = [](const char* what) { return progress_reporter(what); };
  return o;
}

/// The one place a failure becomes an exit status and a message, by the
/// error's type (strapdown/errors.hpp); a message without a file gets the
/// config's name, and the CLI adds its own hints to the library's words.
[[noreturn]] void fail(const Options& o, const std::exception& e) {
  const auto* error = dynamic_cast<const strapdown::Error*>(&e);
  std::string text = error && !error->file.empty() ? e.what() : o.config + ": " + e.what();
  if (const auto* option = dynamic_cast<const strapdown::OptionError*>(&e))
    usage_failure("--" + option->option + ": " + option->message);
  if (dynamic_cast<const strapdown::FrameError*>(&e) && o.request.table != "orbit") text += ": use --frame inertial";
  if (dynamic_cast<const strapdown::InputError*>(&e)) die(config_error, text);
  if (dynamic_cast<const strapdown::OutputError*>(&e)) die(output_error, text);
  die(numerical_error, text);  // NumericalError, and anything unforeseen
}

}  // namespace

/// The command line's main: the table asked for on stdout or in a file, or
/// an exit status (Exit) and a message on stderr.
inline int run(int argc, char** argv) {
  const Options o = parse_args(argc, argv);
  io::TableOutput out;
  try {
    const io::Config cfg = io::load_config(o.config);
    for (const auto& w : cfg.warnings) std::cerr << program << ": " << w.text << "\n";
    io::TableNotes notes;
    out = o.check ? io::TableOutput{io::config_summary(cfg, o.request.integrator.value_or(cfg.integration.method),
                                                       o.request.step_s.value_or(cfg.integration.step_s)),
                                    {}}
                  : io::make_table(cfg, o.request, notes);
    for (const std::string& w : io::warnings(notes)) std::cerr << program << ": " << w << "\n";
  } catch (const std::exception& e) {
    fail(o, e);
  }
  try {
    if (!o.samples_out.empty()) io::write_text_file(o.samples_out, out.samples);
    if (o.output.empty() || o.output == "-") {
      std::cout << out.table;
      std::cout.flush();
      if (!std::cout) throw strapdown::OutputError("cannot write to stdout");
    } else {
      io::write_text_file(o.output, out.table);
    }
  } catch (const strapdown::OutputError& e) {
    die(output_error, e.what());
  }
  return ok;
}

}  // namespace strapdown_budget

#ifndef STRAPDOWN_CLI_NO_MAIN
int main(int argc, char** argv) { return strapdown_budget::run(argc, argv); }
#endif
