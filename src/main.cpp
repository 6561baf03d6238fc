// strapdown_budget: the command-line front end. Parse flags
// (cli_options.cpp), load the config, call the library through its table
// registry (strapdown/io/tables.hpp), write one CSV table. No physics here.

#include "cli_options.hpp"

#include "strapdown/errors.hpp"
#include "strapdown/io/config.hpp"
#include "strapdown/io/tables.hpp"
#include "strapdown/io/text_file.hpp"

#include <exception>
#include <iostream>
#include <string>

namespace strapdown_budget {
namespace {

namespace io = strapdown::io;

/// The one place a failure becomes an exit status and a message, by the
/// error's type (strapdown/errors.hpp); a message without a file gets the
/// config's name, and the CLI adds its own hints to the library's words.
[[noreturn]] void fail(const Options& o, const std::exception& e) {
  const auto* error = dynamic_cast<const strapdown::Error*>(&e);
  std::string text = error && !error->file.empty() ? e.what() : o.config + ": " + e.what();
  if (const auto* option = dynamic_cast<const strapdown::OptionError*>(&e))
    usage_failure("--" + option->option + ": " + option->message);
  if (dynamic_cast<const strapdown::FrameError*>(&e) && o.request.table != "orbit") text += ": use --frame inertial";
  if (dynamic_cast<const strapdown::AidingError*>(&e)) text += " (--aiding off)";
  if (dynamic_cast<const strapdown::InputError*>(&e)) die(config_error, text);
  if (dynamic_cast<const strapdown::OutputError*>(&e)) die(output_error, text);
  die(numerical_error, text);  // NumericalError, and anything unforeseen
}

/// The command line's main: the table asked for on stdout or in a file, or
/// an exit status (Exit) and a message on stderr.
int run(int argc, char** argv) {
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

}  // namespace
}  // namespace strapdown_budget

int main(int argc, char** argv) { return strapdown_budget::run(argc, argv); }
