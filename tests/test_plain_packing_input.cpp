// A parameter file whose packing is a plain x y z r list (YADE's
// export.text / ymport.text format, no bdem header): load_packing reads it
// with the file's scale and aggregate radius, and a bdem packing file still
// goes to the bdem reader. (bdem/concrete/run_config.hpp, io/plain_spheres.hpp)
#include "check.hpp"

#include <bdem/concrete/config_json.hpp>
#include <bdem/concrete/run_config.hpp>
#include <bdem/io/packing_text.hpp>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

int main() {
  const fs::path dir = fs::temp_directory_path() / "bdem_test_plain_packing_input";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream f(dir / "yade.txt");  // mm, as a YADE script might write it
    f << "#format x_y_z_r\n";
    f << "0 0 0 6\n20 0 0 1.2\n0 20 0 1.0\n0 0 20 1.5\n";
  }
  {
    std::ofstream f(dir / "plain.json");
    f << R"({"packing": {"file": "yade.txt", "scale": 0.001, "aggregate_radius": 0.0025}})";
  }
  bdem::CompressionRunConfig cfg;
  bdem::read_compression_config((dir / "plain.json").string(), cfg);
  CHECK(!bdem::is_packing_text(cfg.packing_file));
  const auto p = bdem::load_packing(cfg, false);
  CHECK(p.size() == 4);
  CHECK(std::abs(p.radius[0] - 6e-3) < 1e-15 && std::abs(p.radius[1] - 1.2e-3) < 1e-15);
  CHECK(p.phase[0] == p.phase_id("aggregate"));  // r 6 mm >= 2.5 mm
  CHECK(p.phase[1] == p.phase_id("mortar") && p.phase[2] == p.phase_id("mortar"));
  // The stored parameter file reads back to the same options.
  const auto j = bdem::compression_config_json(cfg, false, {}, 0, 3e-3);
  CHECK(j["packing"]["scale"].get<double>() == 0.001);
  CHECK(j["packing"]["aggregate_radius"].get<double>() == 0.0025);
  // A bdem packing file is still read as one.
  bdem::write_packing_text((dir / "bdem.txt").string(), p);
  CHECK(bdem::is_packing_text((dir / "bdem.txt").string()));
  cfg.packing_file = (dir / "bdem.txt").string();
  const auto q = bdem::load_packing(cfg, false);
  CHECK(q.size() == 4 && q.radius[3] == p.radius[3]);
  fs::remove_all(dir);
  return check::report("test_plain_packing_input");
}
