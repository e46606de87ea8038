// Malformed JSON parameter files of the drivers (io/json_config.hpp and
// the concrete model's reader, concrete/config_json.hpp), one class per block: each is
// refused with a bdem::Error naming the file and the line and column or the
// key path, and saying what was expected. Needs nlohmann_json (header
// only); without it the test is skipped (exit 77).
#if __has_include(<nlohmann/json.hpp>)
#include "check.hpp"

#include <bdem/concrete/config_json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;
const fs::path dir = "test_input_config.d";

std::string write(const std::string& name, const std::string& text) {
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

bdem::CompressionRunConfig read(const std::string& name, const std::string& text) {
  bdem::CompressionRunConfig c;
  bdem::read_compression_config(write(name, text), c);
  return c;
}

}  // namespace

int main() {
  using bdem::config::Json;
  using ConfigSection = bdem::config::Section;

  std::puts("a valid file with comments reads");
  {
    const auto c = read("ok.json", "{ // parameters\n \"run\": {\"damping\": 0.2, \"vtk\": false},\n"
                                   " \"protocol\": {\"type\": \"monotonic\", \"final_strain\": 0.004}}\n");
    CHECK(c.run.damping == 0.2 && !c.vtk && c.protocol.segments.size() == 1);
  }
  std::puts("missing file, directory");
  {
    CHECK_THROWS_WITH(bdem::config::read_json("no_such_dir/p.json"), "no_such_dir/p.json", "cannot be opened");
    fs::create_directories(dir / "sub.json");
    CHECK_THROWS_WITH(bdem::config::read_json((dir / "sub.json").string()), "sub.json", "is a directory");
  }
  std::puts("syntax error: file, line and column");
  {
    CHECK_THROWS_WITH(read("syntax.json", "{\n  \"run\": {\n    \"damping\": 0.2,\n  }\n}\n"),
                      "syntax.json:4:3: not valid JSON", "syntax error");
    CHECK_THROWS_WITH(read("value.json", "{\"run\": {\"damping\": 0.2.1}}"), "value.json:1:", "not valid JSON");
    CHECK_THROWS_WITH(read("empty.json", ""), "empty.json:1:1: not valid JSON", "unexpected end of input");
    CHECK_THROWS_WITH(read("nan.json", "{\"run\": {\"damping\": NaN}}"), "nan.json:1:", "not valid JSON");
  }
  std::puts("a number beyond double range (found by fuzz_json_config: nlohmann's out_of_range escaped)");
  {
    CHECK_THROWS_WITH(read("overflow.json", "{\"run\":\n {\"damping\": 1e400}}"),
                      "overflow.json:2:14: not valid JSON", "number overflow", "'1e400'",
                      "within double range");
    CHECK_THROWS_WITH(bdem::config::parse_json_text("[-1e999]", "inline"), "inline:1:2:", "'-1e999'");
  }
  std::puts("unknown key: its path, and the keys expected there");
  {
    CHECK_THROWS_WITH(read("unknown.json", "{\"model\": {\"contact\": {\"yong\": 1e9}}}"),
                      "unknown.json: unknown key 'model.contact.yong'", "expected one of:", "young");
    CHECK_THROWS_WITH(read("top.json", "{\"modle\": {}}"), "top.json: unknown key 'modle'", "model");
  }
  std::puts("a key given twice (nlohmann alone would keep the last)");
  CHECK_THROWS_WITH(read("twice.json", "{\"model\": {\"gamma\": 0.3, \"gamma\": 0.5}}"),
                    "twice.json: key 'model.gamma' is given twice", "expected each key once");
  std::puts("wrong type: string for a number, number for a section, array element");
  {
    CHECK_THROWS_WITH(read("type.json", "{\"run\": {\"damping\": \"0.3\"}}"),
                      "type.json: key 'run.damping': expected a number, found a string");
    CHECK_THROWS_WITH(read("section.json", "{\"model\": {\"mortar\": 3}}"),
                      "section.json: key 'model.mortar': expected an object", "found an integer");
    CHECK_THROWS_WITH(read("array.json", "{\"protocol\": {\"type\": \"cyclic\", \"multiples\": [0.5, \"1\"]}}"),
                      "array.json: key 'protocol.multiples[1]': expected a number, found a string");
    CHECK_THROWS_WITH(read("bool.json", "{\"run\": {\"vtk\": 1}}"), "key 'run.vtk': expected true or false");
    CHECK_THROWS_WITH(read("int.json", "{\"run\": {\"output_every\": 10.5}}"),
                      "key 'run.output_every': expected an integer, found a number");
    CHECK_THROWS_WITH(read("toplevel.json", "[1, 2]"), "toplevel.json: the top level: expected an object",
                      "found an array");
  }
  std::puts("run keys of the speed ramp and the time-step tools: read, passed on, range-checked");
  {
    const auto c = read("tools.json", "{\"run\": {\"reversal_strain\": 2e-4, \"time_step_target\": 5e-8,"
                                      " \"adaptive_time_step\": true}}");
    const auto& t = c.run;
    CHECK(t.reversal_strain == 2e-4 && t.time_step_target == 5e-8 && t.adaptive_time_step);
    const auto d = read("tools_default.json", "{\"run\": {}}");
    CHECK(d.run.reversal_strain == 0 && d.run.time_step_target == 0 && !d.run.adaptive_time_step && d.run.strain_rate == 0.1);
    CHECK_THROWS_WITH(read("ramp.json", "{\"run\": {\"reversal_strain\": -1e-4}}"),
                      "key 'run.reversal_strain'", "-0.0001");
    CHECK_THROWS_WITH(read("target.json", "{\"run\": {\"time_step_target\": -1}}"),
                      "key 'run.time_step_target'");
    CHECK_THROWS_WITH(read("adaptive.json", "{\"run\": {\"adaptive_time_step\": 1}}"),
                      "key 'run.adaptive_time_step': expected true or false");
  }
  std::puts("tension, tension-compression and repeated protocols; glue_depth: read, written back, range-checked");
  {
    using bdem::SegmentKind;
    const auto t = read("tension.json", "{\"protocol\": {\"type\": \"tension\", \"final_strain\": 2e-3},"
                                        " \"run\": {\"glue_depth\": 0.002}}");
    CHECK(t.protocol.segments == (std::vector<bdem::Segment>{{SegmentKind::pull_to_strain, 2e-3}}));
    CHECK(t.run.glue_depth == 0.002);
    CHECK(bdem::compression_config_json(t, false, {}, 0, 0.006)["run"]["glue_depth"] == 0.002);
    CHECK(read("tension_default.json", "{\"protocol\": {\"type\": \"tension\"}}").protocol.segments ==
          bdem::Protocol::direct_tension(1e-3).segments);
    CHECK(read("glue_default.json", "{}").run.glue_depth == 0);
    const auto tc = read("tc.json", "{\"protocol\": {\"type\": \"tension_compression\", \"eps_c\": 0.002,"
                                    " \"tensile_strain\": 5e-4}}");
    CHECK(tc.protocol.segments == bdem::Protocol::tension_compression(5e-4, 1e-3).segments);
    const auto r = read("rep.json", "{\"protocol\": {\"type\": \"repeated\", \"eps_c\": 0.002, \"multiple\": 0.7,"
                                    " \"cycles\": 4, \"sigma_min\": 2e5}}");
    CHECK(r.protocol.segments == bdem::Protocol::repeated(0.002, 0.7, 4, 2e5).segments);
    CHECK(read("rep_default.json", "{\"protocol\": {\"type\": \"repeated\"}}").protocol.segments ==
          bdem::Protocol::repeated(0.0022, 0.8, 10, 0.5e6).segments);
    CHECK_THROWS_WITH(read("tension_neg.json", "{\"protocol\": {\"type\": \"tension\", \"final_strain\": -1e-3}}"),
                      "key 'protocol.final_strain'", "-0.001");
    CHECK_THROWS_WITH(read("rep_cycles.json", "{\"protocol\": {\"type\": \"repeated\", \"cycles\": 0}}"),
                      "key 'protocol.cycles'", "[1, 10000]");
    CHECK_THROWS_WITH(read("rep_key.json", "{\"protocol\": {\"type\": \"tension\", \"multiples\": [1]}}"),
                      "unknown key 'protocol.multiples'");
    CHECK_THROWS_WITH(read("glue_neg.json", "{\"run\": {\"glue_depth\": -1}}"), "key 'run.glue_depth'");
    write("pull.txt", "pull_to_strain 1e-3\nload_to_strain 1e-3\n");
    CHECK(read("pfile_pull.json", "{\"protocol\": {\"type\": \"file\", \"file\": \"pull.txt\"}}").protocol.pulls());
  }
  std::puts("end caps: read, written back, range-checked");
  {
    const auto c = read("caps.json", "{\"model\": {\"caps\": {\"depth\": 0.004, \"strength_factor\": 5}}}");
    CHECK(c.model.caps.depth == 0.004 && c.model.caps.strength_factor == 5);
    const auto back = bdem::compression_config_json(c, false, {}, 0, 0.006);
    CHECK(back["model"]["caps"]["depth"] == 0.004 && back["model"]["caps"]["strength_factor"] == 5.0);
    const auto d = read("caps_default.json", "{\"model\": {}}");
    CHECK(d.model.caps.depth == 0 && !d.model.caps.enabled());
    CHECK_THROWS_WITH(read("caps_depth.json", "{\"model\": {\"caps\": {\"depth\": -0.001}}}"),
                      "key 'model.caps.depth'", "-0.001");
    CHECK_THROWS_WITH(read("caps_factor.json", "{\"model\": {\"caps\": {\"strength_factor\": 0.5}}}"),
                      "key 'model.caps.strength_factor'", "[1, inf)");
    CHECK_THROWS_WITH(read("caps_key.json", "{\"model\": {\"caps\": {\"thickness\": 0.004}}}"),
                      "unknown key 'model.caps.thickness'", "depth, strength_factor");
  }
  std::puts("integer too large for the reader");
  CHECK_THROWS_WITH(read("big.json", "{\"run\": {\"output_every\": 18446744073709551615}}"),
                    "key 'run.output_every': expected an integer <=");
  std::puts("a choice outside its list");
  {
    CHECK_THROWS_WITH(read("preset.json", "{\"packing\": {\"preset\": \"huge\"}}"),
                      "key 'packing.preset': expected \"default\" or \"paper\"");
    CHECK_THROWS_WITH(read("ptype.json", "{\"protocol\": {\"type\": \"sine\"}}"),
                      "key 'protocol.type': expected \"cyclic\", \"monotonic\", \"file\", \"tension\", "
                      "\"tension_compression\" or \"repeated\"");
    CHECK_THROWS_WITH(read("soft.json", "{\"model\": {\"itz\": {\"softening\": \"cubic\"}}}"),
                      "key 'model.itz.softening'", "\"linear\" or \"exponential\"");
  }
  std::puts("out of range through the model's checks: negative Young's modulus, friction < 0, gamma <= 0");
  {
    CHECK_THROWS_WITH(read("young.json", "{\"model\": {\"contact\": {\"young\": -30e9}}}"), "young",
                      "-30000000000");
    CHECK_THROWS_WITH(read("friction.json", "{\"model\": {\"platen\": {\"friction\": -0.1}}}"), "friction",
                      "-0.1");
    CHECK_THROWS_WITH(read("gamma.json", "{\"model\": {\"gamma\": 0}}"), "gamma", "= 0");
    CHECK_THROWS_WITH(read("rho.json", "{\"model\": {\"mortar\": {\"rho_c\": 1.5}}}"), "rho_c", "1.5");
    CHECK_THROWS_WITH(read("every.json", "{\"run\": {\"output_every\": 0}}"), "key 'run.output_every'",
                      "integer");
    CHECK_THROWS_WITH(read("eps.json", "{\"protocol\": {\"type\": \"monotonic\", \"final_strain\": -0.01}}"),
                      "protocol", "-0.01");
  }
  std::puts("range checks of the reader itself: the file, the key path, the value, the interval");
  {
    const std::string name = "range.json";
    const Json j = bdem::config::parse_json_text(
        "{\"contact\": {\"young\": -1e9, \"friction\": -0.1}, \"gamma\": 0, \"damping\": 1.0, "
        "\"every\": -2}",
        name);
    ConfigSection root(j, name, "");
    auto contact = root.section("contact");
    CHECK_THROWS_WITH(contact.number("young", 1e9, bdem::config::positive()),
                      "range.json: key 'contact.young' = -1000000000: expected a number in (0, inf)");
    CHECK_THROWS_WITH(contact.number("friction", 0.5, bdem::config::non_negative()),
                      "key 'contact.friction' = -0.10000000000000001", "[0, inf)");
    CHECK_THROWS_WITH(root.number("gamma", 0.3, bdem::config::positive()), "key 'gamma' = 0", "(0, inf)");
    CHECK_THROWS_WITH(root.number("damping", 0.3, bdem::config::half_open(0, 1)), "key 'damping' = 1",
                      "a number in [0, 1)");
    CHECK_THROWS_WITH(root.integer("every", 1, 1, 1000000), "key 'every' = -2", "an integer in [1, 1000000]");
    CHECK(root.number("absent", 0.25, bdem::config::half_open(0, 1)) == 0.25);
  }
  std::puts("protocol file named by the parameter file: missing, malformed");
  {
    CHECK_THROWS_WITH(read("pfile.json", "{\"protocol\": {\"type\": \"file\", \"file\": \"nope.txt\"}}"),
                      "protocol file", "nope.txt", "cannot be opened");
    write("bad_protocol.txt", "load_to_strain 0.002\nload_to_strain 0.001\n");
    CHECK_THROWS_WITH(read("pfile2.json", "{\"protocol\": {\"type\": \"file\", \"file\": \"bad_protocol.txt\"}}"),
                      "bad_protocol.txt:2:", "must exceed the previous one");
    CHECK_THROWS_WITH(read("pfile3.json", "{\"protocol\": {\"type\": \"file\"}}"), "key 'protocol.file'",
                      "the protocol file name");
  }
  std::puts("missing packing file: named with the folder of the parameter file");
  {
    const auto c = read("packing.json", "{\"packing\": {\"file\": \"missing_packing.txt\"}}");
    CHECK(check::contains(c.packing_file, "test_input_config.d"));
    CHECK_THROWS_WITH(bdem::load_packing(c, false), "test_input_config.d", "missing_packing.txt",
                      "cannot open for reading");
  }
  std::puts("the shipped parameter files read");
  const fs::path configs = fs::path(__FILE__).parent_path() / ".." / "examples" / "configs";
  if (fs::is_directory(configs))
    for (const auto& e : fs::directory_iterator(configs))
      if (e.path().extension() == ".json") {
        bdem::CompressionRunConfig c;
        bdem::read_compression_config(e.path().string(), c);
        std::printf("  %s: %zu protocol segments\n", e.path().filename().c_str(), c.protocol.segments.size());
      }
  fs::remove_all(dir);
  return check::report("test_input_config");
}
#else
#include <cstdio>
int main() {
  std::puts("test_input_config: nlohmann_json not found, skipped");
  return 77;
}
#endif
