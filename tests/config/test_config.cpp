// SPDX-License-Identifier: MIT
// Case-file reading: the bad-case corpus (every class of bad input names file, line, key, value),
// --set overrides with the same validation, defaults listed, SI conversion.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "granutherm/config/case.hpp"
#include "granutherm/config/case_schema.hpp"

namespace fs = std::filesystem;
using namespace gt::config;

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// "# expect-key: ...", "# expect-line: N", "# expect-text: ..." header lines of a bad case.
std::string expectation(const std::string& text, const std::string& what) {
  std::smatch m;
  std::regex re("# expect-" + what + ":[ ]?([^\\n]*)");
  return std::regex_search(text, m, re) ? m[1].str() : std::string("<none>");
}

const std::string kQuickstart = std::string(GT_SOURCE_DIR) + "/cases/shear_bed.yaml";

}  // namespace

TEST(BadCases, EveryFileInTheCorpusFailsNamingKeyAndLine) {
  const fs::path dir = fs::path(GT_SOURCE_DIR) / "tests/data/bad_cases";
  int checked = 0;
  for (const auto& f : fs::directory_iterator(dir)) {
    if (f.path().extension() != ".yaml") continue;
    const std::string text = read_file(f.path());
    const std::string key = expectation(text, "key");
    const std::string line = expectation(text, "line");
    const std::string msg = expectation(text, "text");
    ASSERT_NE(line, "<none>") << f.path() << " lacks its expect-line header";
    try {
      load_case(f.path().string(), case_schema());
      ADD_FAILURE() << f.path().filename() << ": accepted, but it is a bad case";
    } catch (const gt::ConfigError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.file(), f.path().string()) << what;
      EXPECT_EQ(e.key(), key) << f.path().filename() << ": " << what;
      EXPECT_EQ(std::to_string(e.line()), line) << f.path().filename() << ": " << what;
      EXPECT_NE(what.find(msg), std::string::npos)
          << f.path().filename() << ": '" << msg << "' not in: " << what;
      EXPECT_NE(what.find(f.path().string()), std::string::npos) << what;
    }
    ++checked;
  }
  EXPECT_GE(checked, 20);
}

TEST(BadCases, MissingFileIsAConfigError) {
  try {
    load_case("/nonexistent/case.yaml", case_schema());
    FAIL();
  } catch (const gt::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/case.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(Quickstart, LoadsWithSIValuesAndListsDefaults) {
  ResolvedCase c = load_case(kQuickstart, case_schema());
  EXPECT_DOUBLE_EQ(c.si("materials.PA6.density"), 1150.0);
  EXPECT_DOUBLE_EQ(c.si("materials.PA6.shear_modulus"), 6e8);
  EXPECT_DOUBLE_EQ(c.si("materials.steel.shear_modulus"), 8e10);
  EXPECT_DOUBLE_EQ(c.si("interactions[1].restitution"), 0.75);
  EXPECT_EQ(c.names("materials"), (std::vector<std::string>{"PA6", "steel"}));
  EXPECT_EQ(c.size("interactions"), 2u);
  // Given in the file: not a default. Not given: a default, and listed.
  EXPECT_FALSE(c.entry("numerics.dem.time_step_fraction").defaulted);
  EXPECT_TRUE(c.entry("numerics.dem.neighbor_skin_fraction").defaulted);
  EXPECT_DOUBLE_EQ(c.si("numerics.dem.neighbor_skin_fraction"), 0.1);
  EXPECT_DOUBLE_EQ(c.si("output.frame_interval"), 1e-3);
  const auto& d = c.defaults_applied();
  EXPECT_NE(std::find(d.begin(), d.end(), "numerics.seed = 1"), d.end());
  EXPECT_NE(std::find(d.begin(), d.end(), "output.frame_interval = 1 ms"), d.end());
  EXPECT_EQ(std::find(d.begin(), d.end(), "numerics.dem.time_step_fraction = 0.2"), d.end());
  // The resolved YAML echoes user values and the defaults applied.
  EXPECT_NE(c.yaml().find("yield_strength: 70 MPa"), std::string::npos) << c.yaml();
  EXPECT_NE(c.yaml().find("frame_interval: 1 ms"), std::string::npos) << c.yaml();
  // No physical parameter is ever defaulted: only numerics, output and the documented model choices
  // (contact laws; heat: mode, screw model, sensor lag, the bridge's and the barrel mesh's numerics, the
  // seed's water-bath procedure, 36 s into 5 L at 20 degC, which issue 7 makes the default).
  auto allowed_default = [](const std::string& entry) {
    for (const char* prefix :
         {"numerics.", "output.", "contact.", "feed_run.until ", "feed_run.stationarity.", "heat.mode ",
          "heat.screw ", "heat.bridge.", "heat.water_bath.", "heat.barrel.radial_cells ",
          "heat.barrel.axial_cell_length ", "heat.barrel.radial_growth ", "heat.barrel.heat_capacity_scale "})
      if (entry.rfind(prefix, 0) == 0) return true;
    // an ideal sensor unless a lag is given (the steady answers do not depend on it)
    return entry.rfind("heat.thermocouples[", 0) == 0 && entry.find("].time_constant ") != std::string::npos;
  };
  for (const auto& entry : d) EXPECT_TRUE(allowed_default(entry)) << entry;
  // The same holds for the default case (the reduced test stand) and the full-size cases.
  for (const char* f : {"quickstart.yaml", "test_stand_30mm.yaml", "screw_60mm.yaml"}) {
    ResolvedCase q = load_case(std::string(GT_SOURCE_DIR) + "/cases/" + f, case_schema());
    for (const auto& entry : q.defaults_applied()) EXPECT_TRUE(allowed_default(entry)) << f << ": " << entry;
  }
}

TEST(Overrides, SetReplacesAValueAndIsValidatedTheSameWay) {
  ResolvedCase c =
      load_case(kQuickstart, case_schema(), {parse_override("materials.PA6.density=1140 kg/m^3")});
  EXPECT_DOUBLE_EQ(c.si("materials.PA6.density"), 1140.0);
  EXPECT_NE(c.yaml().find("1140 kg/m^3"), std::string::npos);

  ResolvedCase c2 =
      load_case(kQuickstart, case_schema(), {parse_override("interactions[0].sliding_friction=0.7")});
  EXPECT_DOUBLE_EQ(c2.si("interactions[0].sliding_friction"), 0.7);

  // A default key can be set, and then it is not listed as a default.
  ResolvedCase c3 = load_case(kQuickstart, case_schema(), {parse_override("numerics.seed=42")});
  EXPECT_EQ(c3.integer("numerics.seed"), 42);
  EXPECT_FALSE(c3.entry("numerics.seed").defaulted);

  try {
    load_case(kQuickstart, case_schema(), {parse_override("materials.PA6.density=3 kg")});
    FAIL();
  } catch (const gt::ConfigError& e) {
    EXPECT_EQ(e.key(), "materials.PA6.density");
    EXPECT_EQ(e.file(), "--set materials.PA6.density=3 kg");
    EXPECT_NE(std::string(e.what()).find("wrong unit"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_case(kQuickstart, case_schema(), {parse_override("materials.PA6.colour=red")}),
               gt::ConfigError);
  EXPECT_THROW(load_case(kQuickstart, case_schema(), {parse_override("interactions[7].restitution=0.5")}),
               gt::ConfigError);
  // A section the file leaves to its defaults can be overridden too.
  ResolvedCase c4 =
      load_case(kQuickstart, case_schema(), {parse_override("output.timeseries_interval=1 ms")});
  EXPECT_DOUBLE_EQ(c4.si("output.timeseries_interval"), 1e-3);
  EXPECT_DOUBLE_EQ(c4.si("output.thermo_interval"), 5.0);  // its other keys keep their defaults
  EXPECT_THROW(parse_override("no_equals_sign"), gt::ConfigError);
  EXPECT_THROW(load_case(kQuickstart, case_schema(), {parse_override("a..b=1")}), gt::ConfigError);
}

TEST(Schema, MarkdownListsEveryKeyWithItsRange) {
  const std::string md = schema_markdown(case_schema(), "Case-file reference");
  EXPECT_NE(md.find("`materials.<name>.density`"), std::string::npos) << md;
  EXPECT_NE(md.find("`interactions[i].restitution`"), std::string::npos) << md;
  EXPECT_NE(md.find("0 < x <= 1"), std::string::npos);
  EXPECT_NE(md.find("default `0.2`"), std::string::npos);
}
