// libFuzzer target for the config loader: any bytes must give a Config or a
// ConfigError, never a crash, a hang or a sanitizer report. Build with
// -DSTRAPDOWN_FUZZ=ON and clang (README, "Fuzzing").

#include "strapdown/analysis/covariance.hpp"
#include "strapdown/instruments/sources.hpp"
#include "strapdown/io/config.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const strapdown::io::Config cfg = strapdown::io::parse_config(text, "fuzz.yaml");
    // What a run does next without integrating: the event grid and sources.
    cfg.visit([&](const auto& traj) { (void)strapdown::make_timeline(traj, cfg.integration.step_s).total_steps(); });
    (void)strapdown::sources(cfg.instruments).size();
    (void)strapdown::random_terms(cfg.instruments).size();
  } catch (const strapdown::ConfigError&) {
  } catch (const strapdown::TimelineError&) {
  }
  return 0;
}
