#pragma once
// The JSON records of a concrete compression run (needs nlohmann-json, as
// every *json* header): the inputs a fresh run stores in its work folder
// (packing.txt, protocol.txt, run_config.json, and source.json: where the
// run came from), and summary.json, its outputs in numbers.
#include <bdem/concrete/config_json.hpp>
#include <bdem/concrete/run_config.hpp>
#include <bdem/concrete/sample_counts.hpp>
#include <bdem/io/checkpoint.hpp>
#include <bdem/io/packing_text.hpp>
#include <bdem/rig/compression_test.hpp>
#include <bdem/run/run_folder.hpp>
#include <bdem/run/summary.hpp>

#include <filesystem>
#include <string>

namespace bdem {

// A fresh run's inputs, into its (empty) work folder: the packing, the
// protocol and the stored parameter file that --resume reads, and
// source.json: the parameter file given (`config_file`, empty: the
// built-in defaults), the packing's origin and `sample` (sample_json).
inline void store_compression_inputs(const RunFolder& folder, const CompressionRunConfig& cfg,
                                     const Packing<double>& packing, const std::string& config_file,
                                     const config::Json& sample, const std::string& stored_config) {
  using config::Json;
  const std::filesystem::path& work = folder.work();
  if (!cfg.packing_file.empty())
    std::filesystem::copy_file(cfg.packing_file, work / "packing.txt",
                               std::filesystem::copy_options::overwrite_existing);
  else
    write_packing_text((work / "packing.txt").string(), packing);
  write_file_atomically(work / "protocol.txt", cfg.protocol.to_text());
  write_file_atomically(work / "run_config.json", stored_config);
  const Json source{{"config_file", config_file.empty() ? std::string("built-in defaults") : config_file},
                    {"config", config_file.empty() ? Json("built-in defaults") : Json::parse(cfg.config_text)},
                    {"packing", cfg.packing_file.empty() ? "generated:" + cfg.packing_preset : cfg.packing_file},
                    {"sample", sample}};
  write_file_atomically(work / "source.json", source.dump(2) + "\n");
}

// source.json of a run to resume.
inline config::Json stored_compression_source(const RunFolder& folder) {
  const std::filesystem::path p = folder.work() / "source.json";
  if (!std::filesystem::exists(p)) throw Error(p.string() + ": missing (not a folder of this driver?)");
  return config::read_json(p.string());
}

// What happened in the run, for summary.json (with source.json, and the
// sample for a source.json without one).
struct CompressionRunFacts {
  std::string program;
  bool stopped = false, resumed = false;
  int threads = 1;
  double wall_seconds = 0;
  double dt = 0;              // the time step when the run (or its last part) started
  std::size_t bonds0 = 0;     // bonds created
  std::size_t bonds_broken = 0;
  std::uint64_t steps = 0;
};

inline config::Json compression_summary_json(const CompressionRunFacts& f, const CompressionRunConfig& cfg,
                                             const ConcreteCompressionTest& test, const ConcreteSampleCounts& counts,
                                             const CompressionRunResult& r, const config::Json& source,
                                             const config::Json& sample) {
  using config::Json;
  Json s;
  s["program"] = f.program;
  s["interrupted"] = f.stopped;
  s["particles"] = test.sim->particles().size();
  s["aggregate_particles"] = counts.aggregate;
  s["mortar_particles"] = counts.mortar;
  s["cap_particles"] = counts.caps;
  s["caps_depth"] = cfg.model.caps.depth;
  s["caps_strength_factor"] = cfg.model.caps.strength_factor;
  s["bonds"] = f.bonds0;
  s["bonds_ITZ"] = counts.bonds_itz;
  s["bonds_MM"] = counts.bonds_mm;
  s["bonds_cap"] = counts.bonds_cap;
  s["bonds_broken"] = f.bonds_broken;
  s["steps"] = f.steps;
  s["dt"] = f.dt;
  s["mass_scaling"] = cfg.run.mass_scaling;
  s["strain_rate"] = cfg.run.strain_rate;
  s["time_step_target"] = cfg.run.time_step_target;
  s["adaptive_time_step"] = cfg.run.adaptive_time_step;
  s["added_mass_fraction"] = test.sim->added_mass_fraction();
  s["reversal_strain"] = cfg.run.reversal_strain;
  s["damping"] = cfg.run.damping;
  s["threads"] = f.threads;
  s["wall_time_s"] = f.wall_seconds;
  s["resumed"] = f.resumed;
  s["height"] = test.rig->height0();
  s["area"] = test.rig->area0();
  const auto& p = r.response;
  s["E"] = p.E;
  s["nu"] = p.nu;
  s["f_c"] = p.f_c;
  s["eps_c"] = p.eps_c;
  s["stress_at_1.5_eps_c"] = p.stress_1_5;
  s["stress_at_2_eps_c"] = p.stress_2;
  s["cycles"] = r.cycles.size();
  s["energy_balance_error_max"] = r.energy_balance_error_max;
  s["quasi_static_indicator_max"] = r.quasi_static_indicator_max;
  if (r.tension) {  // direct tension (rig/tension.hpp: what is computed)
    const auto& t = *r.tension;
    s["tension"] = Json{{"f_t", t.f_t}, {"eps_t_peak", t.eps_t_peak}, {"E_t", t.E_t}, {"G_F", t.G_F},
                        {"G_F_post_peak", t.G_F_post_peak}, {"eps_t_end", t.eps_t_end},
                        {"cutoff", t.cutoff}, {"softened", t.softened},
                        {"glued_particles", test.rig->bottom_glue().size() + test.rig->top_glue().size()}};
  }
  s["packing"] = source.at("packing");
  s["sample"] = source.contains("sample") ? source.at("sample") : sample;
  s["config_file"] = source.at("config_file");
  s["config"] = source.at("config");
  return s;
}

}  // namespace bdem
