#pragma once
// The concrete model's JSON parameter files (README, "The run section";
// needs nlohmann-json, as every *json* header): read into a
// CompressionRunConfig with every key checked (io/json_config.hpp: an
// unknown key, a wrong type or a value out of range is a bdem::Error naming
// the file and the key path), and written back so that reading gives the
// same configuration (calibrate's output, a run's stored parameter file).
#include <bdem/concrete/options.hpp>
#include <bdem/concrete/run_config.hpp>
#include <bdem/io/json_config.hpp>
#include <bdem/io/law_params_json.hpp>
#include <bdem/packing/packing.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace bdem {

inline LinearContact<double>::Params read_contact(config::Section s, LinearContact<double>::Params p) {
  using namespace config;
  p.young = s.number("young", p.young, positive());
  p.stiffness_ratio = s.number("stiffness_ratio", p.stiffness_ratio, non_negative());
  p.friction = s.number("friction", p.friction, non_negative());
  return p;
}

// Reads `path` over the defaults in `c`; relative file names in it are
// relative to the file's folder.
inline void read_compression_config(const std::string& path, CompressionRunConfig& c) {
  using namespace config;
  namespace fs = std::filesystem;
  const Json json = read_json(path);
  c.config_text = json.dump(2);
  const fs::path base = fs::path(path).parent_path();
  Section root(json, path, "");
  {
    auto s = root.section("packing");
    c.packing_file = s.text("file", c.packing_file);
    if (!c.packing_file.empty() && fs::path(c.packing_file).is_relative())
      c.packing_file = (base / c.packing_file).string();
    c.packing_preset = s.choice("preset", c.packing_preset, {"default", "paper"});
    c.packing_seed = std::uint64_t(s.integer("seed", long(c.packing_seed), 0, LONG_MAX));
    c.plain.scale = s.number("scale", c.plain.scale, positive());
    c.plain.aggregate_radius = s.number("aggregate_radius", c.plain.aggregate_radius, non_negative());
    c.packing_diameter = s.number("diameter", c.packing_diameter, non_negative());
    c.packing_height = s.number("height", c.packing_height, non_negative());
    if ((c.packing_diameter > 0) != (c.packing_height > 0))
      s.fail("diameter", "both diameter and height (> 0) to override the preset's cylinder");
  }
  {
    auto s = root.section("model");
    c.model.mortar = read_law_params<CyclicDamageBond<double>>(s.section("mortar"), c.model.mortar);
    c.model.itz = read_law_params<CyclicDamageBond<double>>(s.section("itz"), c.model.itz);
    c.model.contact = read_contact(s.section("contact"), c.model.contact);
    c.model.platen = read_contact(s.section("platen"), c.model.platen);
    c.model.bonding.gamma = s.number("gamma", c.model.bonding.gamma, positive());
    c.model.bonding.lambda_b = s.number("lambda_b", c.model.bonding.lambda_b, positive());
    c.model.aggregate_density = s.number("aggregate_density", c.model.aggregate_density, positive());
    c.model.mortar_density = s.number("mortar_density", c.model.mortar_density, positive());
    auto caps = s.section("caps");
    c.model.caps.depth = caps.number("depth", c.model.caps.depth, non_negative());
    c.model.caps.strength_factor = caps.number("strength_factor", c.model.caps.strength_factor, Range{1});
  }
  {
    auto s = root.section("run");
    c.run.damping = s.number("damping", c.run.damping, half_open(0, 1));
    c.run.mass_scaling = s.number("mass_scaling", c.run.mass_scaling, positive());
    c.run.strain_rate = s.number("strain_rate", c.run.strain_rate, positive());
    c.run.reversal_strain = s.number("reversal_strain", c.run.reversal_strain, Range{0, 0.1, true, true});
    c.run.time_step_safety = s.number("time_step_safety", c.run.time_step_safety, Range{0, 1, false, true});
    c.run.time_step_target = s.number("time_step_target", c.run.time_step_target, Range{0, 1, true, false});
    c.run.adaptive_time_step = s.boolean("adaptive_time_step", c.run.adaptive_time_step);
    c.run.output_every = std::uint64_t(s.integer("output_every", long(c.run.output_every), 1, LONG_MAX));
    c.run.glue_depth = s.number("glue_depth", c.run.glue_depth, non_negative());
    c.vtk = s.boolean("vtk", c.vtk);
    c.checkpoint_every = s.integer("checkpoint_every", c.checkpoint_every);
    if (c.checkpoint_every < 0) s.fail("checkpoint_every", "an integer >= 0 (steps; 0: off)");
    c.checkpoint_minutes = s.number("checkpoint_minutes", c.checkpoint_minutes);
    if (!(c.checkpoint_minutes >= 0) || !std::isfinite(c.checkpoint_minutes))
      s.fail("checkpoint_minutes", "a number >= 0 (minutes; 0: off)");
    c.guard_max_move = s.number("guard_max_move", c.guard_max_move);
    if (!(c.guard_max_move >= 0) || !std::isfinite(c.guard_max_move))
      s.fail("guard_max_move", "a number >= 0 (fraction of the radius; 0: off)");
  }
  {
    auto s = root.section("protocol");
    const std::string type = s.choice("type", c.protocol.segments.size() > 1 ? "cyclic" : "monotonic",
                                      {"cyclic", "monotonic", "file", "tension", "tension_compression", "repeated"});
    c.eps_c = s.number("eps_c", c.eps_c, positive());
    if (type == "file") {
      std::string file = s.text("file", "");
      if (file.empty()) s.fail("file", "the protocol file name");
      if (fs::path(file).is_relative()) file = (base / file).string();
      c.protocol = Protocol::read(file);
    } else if (type == "cyclic") {
      const auto multiples = s.numbers("multiples", {0.5, 1.0, 1.5, 2.0, 2.5, 3.0});
      const double sigma_min = s.number("sigma_min", 0.5e6, non_negative());
      try {
        c.protocol = Protocol::cyclic(c.eps_c, multiples, sigma_min);
      } catch (const Error& e) {
        s.fail("multiples", std::string("increasing multiples of eps_c below 0.5 / eps_c (") + e.what() + ")");
      }
    } else if (type == "tension") {  // final_strain: the tensile strain (> 0) of the pull
      c.protocol = Protocol::direct_tension(s.number("final_strain", 1e-3, Range{0, 0.5, false, false}));
    } else if (type == "tension_compression") {
      c.protocol = Protocol::tension_compression(
          s.number("tensile_strain", 1e-3, Range{0, 0.5, false, false}),
          s.number("final_strain", 0.5 * c.eps_c, Range{0, 0.5, false, false}));
    } else if (type == "repeated") {  // Karsan & Jirsa: cycles to multiple * eps_c
      const double multiple = s.number("multiple", 0.8, Range{0, 0.5 / c.eps_c, false, false});
      const long cycles = s.integer("cycles", 10, 1, 10000);
      c.protocol = Protocol::repeated(c.eps_c, multiple, std::size_t(cycles),
                                            s.number("sigma_min", 0.5e6, non_negative()));
    } else {
      c.protocol = Protocol::monotonic(s.number("final_strain", 3.0 * c.eps_c, Range{0, 0.5, false, false}));
    }
  }
  try {
    c.model.validate();  // what involves two keys (mu_r <= mu_b, ...)
  } catch (const Error& e) {
    throw Error(path + ": model: " + e.what());
  }
}

inline config::Json contact_json(const LinearContact<double>::Params& p) {
  using config::Json;
  return Json{{"young", p.young}, {"stiffness_ratio", p.stiffness_ratio}, {"friction", p.friction}};
}

// A parameter file that read_compression_config reads back to `c`
// (protocol: cyclic with the given multiples, or monotonic to final_strain).
inline config::Json compression_config_json(const CompressionRunConfig& c, bool cyclic,
                                             const std::vector<double>& multiples, double sigma_min,
                                             double final_strain) {
  using config::Json;
  Json j;
  j["packing"] = Json{{"preset", c.packing_preset}, {"seed", c.packing_seed}};
  if (!c.packing_file.empty()) j["packing"]["file"] = c.packing_file;
  if (c.plain.scale != 1) j["packing"]["scale"] = c.plain.scale;
  if (c.plain.aggregate_radius > 0) j["packing"]["aggregate_radius"] = c.plain.aggregate_radius;
  if (c.packing_diameter > 0) {
    j["packing"]["diameter"] = c.packing_diameter;
    j["packing"]["height"] = c.packing_height;
  }
  j["model"] = Json{{"mortar", law_params_json<CyclicDamageBond<double>>(c.model.mortar)},
                    {"itz", law_params_json<CyclicDamageBond<double>>(c.model.itz)},
                    {"contact", contact_json(c.model.contact)}, {"platen", contact_json(c.model.platen)},
                    {"gamma", c.model.bonding.gamma}, {"lambda_b", c.model.bonding.lambda_b},
                    {"aggregate_density", c.model.aggregate_density},
                    {"mortar_density", c.model.mortar_density},
                    {"caps", Json{{"depth", c.model.caps.depth},
                                  {"strength_factor", c.model.caps.strength_factor}}}};
  j["run"] = Json{{"damping", c.run.damping}, {"mass_scaling", c.run.mass_scaling},
                  {"strain_rate", c.run.strain_rate}, {"reversal_strain", c.run.reversal_strain},
                  {"time_step_safety", c.run.time_step_safety},
                  {"time_step_target", c.run.time_step_target},
                  {"adaptive_time_step", c.run.adaptive_time_step},
                  {"output_every", c.run.output_every}, {"glue_depth", c.run.glue_depth}, {"vtk", c.vtk},
                  {"checkpoint_every", c.checkpoint_every}, {"checkpoint_minutes", c.checkpoint_minutes},
                  {"guard_max_move", c.guard_max_move}};
  if (cyclic)
    j["protocol"] = Json{{"type", "cyclic"}, {"eps_c", c.eps_c}, {"multiples", multiples}, {"sigma_min", sigma_min}};
  else
    j["protocol"] = Json{{"type", "monotonic"}, {"eps_c", c.eps_c}, {"final_strain", final_strain}};
  return j;
}

// The parameter file stored in the work folder: everything the run needs,
// with the packing and the protocol as files beside it.
inline config::Json stored_config_json(const CompressionRunConfig& cfg) {
  using config::Json;
  Json j = compression_config_json(cfg, false, {}, 0, 0);
  j["packing"] = Json{{"file", "packing.txt"}};
  j["protocol"] = Json{{"type", "file"}, {"file", "protocol.txt"}, {"eps_c", cfg.eps_c}};
  return j;
}

// The configuration of a fresh run (not --resume): the built-in defaults
// (the reference concrete, MODEL.md 7), the parameter file (--config, or
// the shipped one), then the command line's sample. `default_config`: the
// parameter file without --config (the shipped one), when it exists;
// `config_used`: the parameter file read, empty for none.
inline CompressionRunConfig compression_run_config(const CompressionOptions& o, bool cyclic,
                                                   const std::string& default_config = {},
                                                   std::string* config_used = nullptr, bool verbose = true) {
  CompressionRunConfig cfg;
  cfg.protocol = cyclic ? Protocol::cyclic(cfg.eps_c, {0.5, 1.0, 1.5, 2.0, 2.5, 3.0}, 0.5e6)
                        : Protocol::monotonic(3.0 * cfg.eps_c);
  std::string config = o.config;
  std::error_code ec;
  if (config.empty() && !default_config.empty() && std::filesystem::exists(default_config, ec))
    config = default_config;
  if (!config.empty()) {
    read_compression_config(config, cfg);
    if (verbose) std::printf("parameters: %s\n", config.c_str());
  }
  apply_sample_options(o, cfg);
  if (config_used) *config_used = config;
  return cfg;
}

// Which sample a run uses: its source (a file, or a preset generated from
// a seed), the particle count per phase and the domain, for the summary.
inline config::Json sample_json(const CompressionRunConfig& cfg, const Packing<double>& packing) {
  using config::Json;
  Json j;
  if (!cfg.packing_file.empty()) {
    j["source"] = "file";
    j["file"] = cfg.packing_file;
  } else {
    j["source"] = "preset";
    j["preset"] = cfg.packing_preset;
    j["seed"] = cfg.packing_seed;
  }
  j["particles"] = packing.size();
  for (std::size_t k = 0; k < packing.phase_names.size(); ++k)
    j["particles_" + packing.phase_names[k]] =
        std::count(packing.phase.begin(), packing.phase.end(), PhaseId(k));
  Json domain{{"kind", packing.domain.kind}};
  for (const auto& [name, value] : packing.domain.parameters) domain[name] = value;
  j["domain"] = domain;
  return j;
}

// The same in one line: "file F" or "preset paper (generated, seed 1)",
// the particle count and the domain in mm.
inline std::string sample_line(const config::Json& sample) {
  std::string line = sample.at("source") == "file"
                         ? "file " + sample.at("file").get<std::string>()
                         : "preset " + sample.at("preset").get<std::string>() + " (generated, seed " +
                               std::to_string(sample.at("seed").get<std::uint64_t>()) + ")";
  line += ", " + std::to_string(sample.at("particles").get<std::size_t>()) + " particles, " +
          sample.at("domain").at("kind").get<std::string>();
  for (const auto& [name, value] : sample.at("domain").items()) {
    if (name == "kind") continue;
    char number[64];
    std::snprintf(number, sizeof number, " %s %.6g mm", name.c_str(), value.get<double>() * 1e3);
    line += number;
  }
  return line;
}

}  // namespace bdem
