// The tests' config fixtures (support_config.hpp).

#include "support_config.hpp"

#include <system_error>
#include <unistd.h>

namespace test {

namespace {
/// The folder, made on first use and removed with everything in it when
/// the process ends.
struct Scratch {
  std::filesystem::path dir =
      std::filesystem::path(STRAPDOWN_TEST_SCRATCH) / ("process_" + std::to_string(::getpid()));
  Scratch() { std::filesystem::create_directories(dir); }
  ~Scratch() {
    std::error_code ignored;
    std::filesystem::remove_all(dir, ignored);
  }
};
}  // namespace

const std::filesystem::path& scratch_dir() {
  static const Scratch scratch;
  return scratch.dir;
}

strapdown::io::Config load_config(const std::string& path) { return strapdown::io::load_config(path); }

strapdown::io::Config parse_config(const std::string& yaml_text, const std::string& name) {
  return strapdown::io::parse_config(yaml_text, name);
}

const strapdown::io::Config& nominal_config() {
  static const strapdown::io::Config cfg = load_config(source_path("configs/nominal.yaml"));
  return cfg;
}

strapdown::io::Config memo_with(const std::string& instruments_yaml) {
  std::string text = strapdown::io::read_text_file(source_path("configs/nominal.yaml"), strapdown::io::max_config_bytes,
                                                   {"config file", "", "YAML"});
  text = text.substr(0, text.find("instruments:")) + instruments_yaml;
  return parse_config(text, source_path("configs/memo_test.yaml"));
}

}  // namespace test
