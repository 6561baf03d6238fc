#pragma once
// The readers of a config's sections (docs/config.md), one per section,
// that parse_config (config.cpp) calls in the document's order. Each
// checks its keys and ranges with the Reader and throws ConfigError at the
// key; each writes SI, except the instruments (config units until
// parse_config converts them).

#include "yaml_reader.hpp"

#include "strapdown/io/config.hpp"

#include <cstddef>
#include <vector>

namespace strapdown::io::detail {

/// `launch:` of the built-in vehicle: gravity, site, elevation
/// (config_vehicle.cpp).
void read_launch(const Reader& rd, const YAML::Node& launch, Missiond& mission);

/// `stages:` of the built-in vehicle, each burn end and coast end noted as
/// an event key of `cfg` (config_vehicle.cpp).
void read_stages(const Reader& rd, const YAML::Node& stages, Missiond& mission, Config& cfg);

/// `attitude_program:`, sorted by start time into mission.program; returns
/// each segment's place in the program, by its file index
/// (config_vehicle.cpp).
std::vector<std::size_t> read_program(const Reader& rd, const YAML::Node& prog, Missiond& mission, Config& cfg);

/// `targeting: {orbit: {...}, free: [...], tolerance_m, tolerance_deg,
/// max_iterations}`; `program_at` is read_program's (config_vehicle.cpp).
Targeting read_targeting(const Reader& rd, const YAML::Node& tg, const Config& cfg,
                         const std::vector<std::size_t>& program_at);

/// `guidance: {stages, target, cycle_s}`; notes where the target is in
/// `cfg` (config_vehicle.cpp).
Guidance read_guidance(const Reader& rd, const YAML::Node& gd, Config& cfg);

/// `vehicle_dispersions: [{stage, thrust_pct, ...}, ...]` of `m`'s stages
/// (config_vehicle.cpp).
std::vector<VehicleDispersion> read_vehicle_dispersions(const Reader& rd, const YAML::Node& vd, const Missiond& m);

/// `instruments:`, a map or the name of a YAML file that holds it, into
/// cfg.instruments in config units (config_instruments.cpp).
void read_instruments(const Reader& config_reader, const YAML::Node& node, Config& cfg);

/// `aiding:` for the flight [t0, tf] and the configured instruments (what
/// `estimate` may name) (config_instruments.cpp).
Aiding read_aiding(const Reader& rd, const YAML::Node& in, double t0, double tf, const InstrumentErrorsd& ins);

/// `trajectory:`: the imported nominal, read and installed in `cfg`
/// (config_trajectory.cpp).
void read_trajectory(const Reader& rd, const YAML::Node& tr, Config& cfg);

}  // namespace strapdown::io::detail
