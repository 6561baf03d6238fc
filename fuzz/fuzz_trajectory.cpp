// libFuzzer target for the trajectory readers: the trajectory CSV, the CCSDS
// OEM and AEM (every version and attitude type), STK .e and .a, and their
// merge. Any bytes must give samples or a ConfigError, never a crash, a
// hang or a sanitizer report. The first byte picks the reader (0 CSV, 1 OEM,
// 2 AEM, 3 STK .e, 4 STK .a, 5 an ephemeris and an attitude of any format
// split at a line "====", 6 an ephemeris with the velocity-frame attitude,
// 7 an OEM in XML, 8 an AEM in XML);
// what reads is then built into a SampledTrajectory (f and w derived where
// absent), its leave-one-out estimate and its step timeline, as a run would.
// STRAPDOWN_FUZZ_READER=N in the environment fixes the reader to N (the
// first byte is then still skipped), to give one reader a run of its own.

#include "strapdown/io/ephemeris.hpp"
#include "strapdown/io/trajectory_csv.hpp"
#include "strapdown/propagation/timeline.hpp"

#include <cstddef>
#include <cstdlib>
#include <cstdint>
#include <string>

namespace {
void fly(strapdown::io::TrajectoryFile f, const std::vector<std::optional<strapdown::Vector3d>>& dvdt = {},
         const std::vector<std::optional<strapdown::Vector3d>>& w = {}) {
  using namespace strapdown;
  try {
    const SampledTrajectoryd tr = f.has_outputs
                                      ? SampledTrajectoryd(std::move(f.samples))
                                      : SampledTrajectoryd::derived(std::move(f.samples), {}, GravityModel::j2,
                                                                    std::numeric_limits<double>::quiet_NaN(), dvdt, w);
    (void)interpolation_estimate(tr.samples());
    (void)tr.outputs(tr.segment(event_intervals(tr).front()), tr.samples().front().t_s);
    (void)make_timeline(tr, 1.0).total_steps();
  } catch (const TrajectoryError&) {
  } catch (const TimelineError&) {
  } catch (const std::invalid_argument&) {  // the injection time outside the samples
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  namespace io = strapdown::io;
  try {
    const auto orbit = [](const std::string& t, const char* name) {
      const io::FileFormat f = io::detect_format(t);
      return f == io::FileFormat::stk_ephemeris ? io::parse_stk_ephemeris(t, name)
             : f == io::FileFormat::oem_xml     ? io::parse_oem_xml(t, name)
                                                : io::parse_oem(t, name);
    };
    const auto attitude = [](const std::string& t, const char* name) {
      const io::FileFormat f = io::detect_format(t);
      return f == io::FileFormat::stk_attitude ? io::parse_stk_attitude(t, name)
             : f == io::FileFormat::aem_xml    ? io::parse_aem_xml(t, name)
                                               : io::parse_aem(t, name);
    };
    static const int forced = std::getenv("STRAPDOWN_FUZZ_READER") ? std::atoi(std::getenv("STRAPDOWN_FUZZ_READER")) : -1;
    switch (forced >= 0 ? forced % 9 : data[0] % 9) {
      case 0: fly(io::parse_trajectory_csv(text, "fuzz.csv")); break;
      case 1: (void)io::parse_oem(text, "fuzz.oem"); break;
      case 2: (void)io::parse_aem(text, "fuzz.aem"); break;
      case 3: (void)io::parse_stk_ephemeris(text, "fuzz.e"); break;
      case 4: (void)io::parse_stk_attitude(text, "fuzz.a"); break;
      case 7: (void)io::parse_oem_xml(text, "fuzz.xml"); break;
      case 8: (void)io::parse_aem_xml(text, "fuzz.xml"); break;
      case 5: {
        const std::size_t cut = text.find("\n====\n");
        if (cut == std::string::npos) return 0;
        const io::OrbitEphemeris oem = orbit(text.substr(0, cut), "fuzz.oem");
        const io::AttitudeEphemeris aem = attitude(text.substr(cut + 6), "fuzz.aem");
        io::MergedEphemeris m = io::merge_ephemerides(oem, "fuzz.oem", aem, "fuzz.aem");
        fly(std::move(m.file), m.dvdt, m.w_b);
        break;
      }
      default: {
        const io::OrbitEphemeris oem = orbit(text, "fuzz.oem");
        io::MergedEphemeris m = io::merge_ephemerides(oem, "fuzz.oem", io::rule_attitude(oem, "fuzz.oem", std::nullopt), "velocity");
        fly(std::move(m.file), m.dvdt, m.w_b);
      }
    }
  } catch (const strapdown::ConfigError&) {
  }
  return 0;
}
