// The command line of strapdown_budget (cli_options.hpp): CLI11's parser
// (Debian's libcli11-dev), the registry's tables and options in the help.

#include "cli_options.hpp"

#include "strapdown/version.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <sstream>
#include <unistd.h>
#include <utility>
#include <vector>

namespace strapdown_budget {

namespace io = strapdown::io;

[[noreturn]] void die(int status, const std::string& message) {
  std::cerr << program << ": " << message << "\n";
  std::exit(status);
}

[[noreturn]] void usage_failure(const std::string& message) {
  std::cerr << program << ": " << message << "\n"
            << "try '" << program << " --help'\n";
  std::exit(usage_error);
}

namespace {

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

/// The flags as given, before they are checked and converted.
struct Given {
  std::string integrator, step, every, samples, seed, threads, frame, sample_range, aiding;
};

/// A CLI11 check that a flag's value is one of `allowed`.
std::function<std::string(const std::string&)> one_of(std::vector<std::string> allowed, std::string what) {
  return [=](const std::string& v) {
    std::string list;
    for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
    return std::find(allowed.begin(), allowed.end(), v) != allowed.end() ? std::string()
                                                                         : "unknown " + what + " '" + v + "' (" + list + ")";
  };
}

/// The command line's flags and argument, read into `o` and `g`.
void add_options(CLI::App& app, Options& o, Given& g) {
  std::vector<std::string> names;
  for (const io::TableInfo& t : io::tables()) names.push_back(t.name);
  app.add_option("--table", o.request.table, table_help())->type_name("T")->check(one_of(names, "table"));
  app.add_option("--integrator", g.integrator,
                 "rk4    fixed-step RK4 (default unless the config says cvode)\n"
                 "cvode  SUNDIALS CVODE, Adams, integration.rtol/atol of the\n"
                 "       config (default 1e-10, 1e-12)")
      ->type_name("I")
      ->check(one_of({"rk4", "cvode"}, "integrator"));
  app.add_option("--step", g.step,
                 "RK4 step in seconds (default: the config's, else 0.01); a\n"
                 "step that would cross an event is shortened to end on it")
      ->type_name("S");
  app.add_option("--frame", g.frame,
                 "local     error components vertical, horizontal, cross-track\n"
                 "          at the nominal injection state, and the orbit\n"
                 "          columns dH, E, da, de, dplane (default)\n"
                 "inertial  " + wrap("components on the inertial axes (dVx..dRz), no orbit columns; for " +
                                         tables_taking(io::frame_option), 50, 10))
      ->type_name("F")
      ->check(one_of({"local", "inertial"}, "frame"));
  app.add_option("--samples", g.samples, "monte-carlo: number of samples (default 1000)")->type_name("N");
  app.add_option("--seed", g.seed,
                 "monte-carlo: seed of the random streams (default 1); the\n"
                 "result is the same for a seed whatever the thread count")
      ->type_name("S");
  app.add_option("--samples-out", o.samples_out,
                 "monte-carlo: also write every sample's errors to F (CSV,\n"
                 "its first line the run: seed, step, a fingerprint)")
      ->type_name("F");
  app.add_option("--sample-range", g.sample_range,
                 "monte-carlo: fly samples A to B-1 of the seed's sequence\n"
                 "(a shard, instead of --samples)")
      ->type_name("A:B");
  app.add_option("--samples-in", o.request.settings.samples_in,
                 "monte-carlo: no flights; the table of the samples in F\n"
                 "(repeatable: shards of --sample-range, together samples\n"
                 "0 to N-1 of this config, seed and step)")
      ->type_name("F");
  app.add_option("--threads", g.threads, tables_taking(io::threads_option) + ": threads (default: all cores)")
      ->type_name("T");
  app.add_option("--every", g.every,
                 "history, trajectory: interval in seconds (default 10 for\n"
                 "history, 0.1 for trajectory), whole RK4 steps")
      ->type_name("S");
  app.add_option("--aiding", g.aiding,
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
}

/// Parses the command line: --help and --version print and exit 0, a
/// flag CLI11 refuses exits 2.
void parse_or_exit(CLI::App& app, int argc, char** argv) {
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
}

/// The given flags converted into `o`'s request; a bad value exits 2.
void convert(const Given& g, Options& o) {
  if (!g.integrator.empty()) o.request.integrator = g.integrator;
  if (o.request.integrator == "cvode" && !io::cvode_available())
    usage_failure("integrator 'cvode' is not available: this build has no SUNDIALS");
  if (!g.step.empty()) o.request.step_s = positive_seconds("--step", g.step);
  if (!g.every.empty()) o.request.settings.every_s = positive_seconds("--every", g.every);
  if (!g.samples.empty()) o.request.settings.samples = std::size_t(whole_number("--samples", g.samples, 1));
  if (!g.seed.empty()) o.request.settings.seed = whole_number("--seed", g.seed, 0);
  if (!g.threads.empty()) o.request.settings.threads = unsigned(whole_number("--threads", g.threads, 1));
  if (!g.frame.empty()) o.frame = g.frame == "local" ? strapdown::Frame::local : strapdown::Frame::inertial;
  o.request.settings.aiding = g.aiding != "off";
  if (!g.sample_range.empty()) {
    const std::string& r = g.sample_range;
    const std::size_t colon = r.find(':');
    if (colon == std::string::npos) usage_failure("--sample-range: '" + r + "' is not A:B");
    const std::uint64_t a = whole_number("--sample-range", r.substr(0, colon), 0),
                        b = whole_number("--sample-range", r.substr(colon + 1), 1);
    if (b <= a) usage_failure("--sample-range: " + r + " is empty (B must be above A)");
    o.request.settings.sample_range = {a, b};
  }
}

/// Refuses the flags the table does not take, and those given together
/// that contradict each other (exit 2).
void check_table_flags(const Given& g, const Options& o) {
  const io::TableInfo table = *io::find_table(o.request.table);
  const io::TableSettings& set = o.request.settings;
  for (const auto& [given, flag] : {std::pair{!o.samples_out.empty(), "--samples-out"},
                                    std::pair{bool(set.sample_range), "--sample-range"},
                                    std::pair{!set.samples_in.empty(), "--samples-in"}})
    if (given && !(table.options & io::samples_option))
      usage_failure(std::string(flag) + " needs --table " + tables_taking(io::samples_option));
  if (set.sample_range && !g.samples.empty()) usage_failure("--sample-range and --samples: give one");
  if (!set.samples_in.empty() && (set.sample_range || !g.samples.empty() || !o.samples_out.empty()))
    usage_failure("--samples-in builds the table from saved samples: no --samples, --sample-range or --samples-out");
  if (o.frame && !(table.options & io::frame_option))
    usage_failure("--frame applies to " + tables_taking(io::frame_option) + ", not to --table " + o.request.table);
}

}  // namespace

Options parse_args(int argc, char** argv) {
  Options o;
  Given g;
  CLI::App app("Linear error budget of a strapdown inertial package at orbit injection\n"
               "(NAL TM-225, the error-matrix method). Writes one CSV table to stdout or FILE.",
               program);
  app.get_formatter()->column_width(20);
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // a repeated flag: the last wins
  app.set_version_flag("--version", std::string(program) + " " + strapdown::version);
  add_options(app, o, g);
  parse_or_exit(app, argc, argv);
  convert(g, o);
  check_table_flags(g, o);
  o.request.settings.frame = o.frame.value_or(strapdown::Frame::local);
  o.request.settings.want_samples = !o.samples_out.empty();
  o.request.settings.progress = [](const char* what) { return progress_reporter(what); };
  return o;
}

}  // namespace strapdown_budget
