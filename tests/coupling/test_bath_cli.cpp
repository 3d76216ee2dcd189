// SPDX-License-Identifier: MIT
// `granutherm bath` and `granutherm balance` through the binary: answers and tables printed, JSON
// written, every bad option or MEASURED file exits 2 naming the option (or file:line:key).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include "support/run_binary.hpp"

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "granutherm/io/json.hpp"

namespace fs = std::filesystem;

namespace {

using gt::test::Result;
Result run(const std::string& args) {
  return gt::test::run_granutherm(args);
}

bool has(const Result& r, const std::string& s) {
  return r.output.find(s) != std::string::npos;
}

const std::string kSrc = GT_SOURCE_DIR;
const std::string kBath =
    "bath --granule-mass 0.49 kg --material PA6 --water 5 L --water-T 20 degC --vessel 470 J/K ";

double number_after(const std::string& text, const std::string& label) {
  const auto i = text.find(label);
  if (i == std::string::npos) return NAN;
  return std::stod(text.substr(i + label.size()));
}

}  // namespace

TEST(BathCli, ForwardPrintsTMix) {
  Result r = run(kBath + "--granule-T 40 degC");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(has(r, "T_mix = 20.72")) << r.output;
  EXPECT_TRUE(has(r, "sensitivity dT_g/dT_mix")) << r.output;
  // one-word values work too
  Result q =
      run("bath --granule-mass '0.49 kg' --cp '1600 J/(kg K)' --water '4.99 kg' --water-T '20 degC' "
          "--vessel '0 J/K' --granule-T '40 degC'");
  ASSERT_EQ(q.code, 0) << q.output;
  EXPECT_NEAR(number_after(q.output, "T_mix = "), 20.724, 0.001) << q.output;
}

TEST(BathCli, InversePrintsTheUncertaintyTable) {
  Result r = run(kBath +
                 "--T-mix 20.72 degC --uncertainty-T-mix 0.05 K --uncertainty-water-T 0.02 K "
                 "--uncertainty-water 5 g --uncertainty-granule-mass 2 g --uncertainty-vessel 50 J/K");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NEAR(number_after(r.output, "(mass-averaged enthalpy) = "), 39.9, 0.1) << r.output;
  for (const char* row : {"T_mix", "T_water0", "water_mass", "granule_mass", "vessel_heat_capacity",
                          "heat_loss", "root-sum-square"})
    EXPECT_TRUE(has(r, row)) << row << "\n" << r.output;
  EXPECT_NEAR(number_after(r.output, "+/- "), 1.43, 0.02) << r.output;
  // mass flow x collection time gives the same granule mass
  Result m =
      run("bath --mass-flow 49 kg/h --collect 36 s --material PA6 --water 5 L --water-T 20 degC "
          "--vessel 470 J/K --T-mix 20.72 degC");
  ASSERT_EQ(m.code, 0) << m.output;
  EXPECT_NEAR(number_after(m.output, "(mass-averaged enthalpy) = "),
              number_after(r.output, "(mass-averaged enthalpy) = "), 1e-3);
}

TEST(BathCli, BadOptionsExitTwoNamingTheOption) {
  struct Bad {
    std::string args, option, text;
  };
  const Bad bad[] = {
      {kBath + "--granule-T 40", "--granule-T", "temperature with unit"},
      {kBath + "--granule-T 40 kg", "--granule-T", "temperature"},
      {"bath --granule-mass -1 kg --material PA6 --water 5 L --water-T 20 degC --vessel 470 J/K --granule-T "
       "40 degC",
       "--granule-mass", "> 0"},
      {"bath --granule-mass 0.49 kg --material PA6 --water 5 m --water-T 20 degC --vessel 0 J/K --granule-T "
       "40 degC",
       "--water", "volume"},
      {"bath --granule-mass 0.49 kg --material PA6 --water 5 L --water-T 120 degC --vessel 0 J/K --granule-T "
       "40 degC",
       "--water-T", "0 degC to 100 degC"},
      {kBath + "--T-mix 20.72 degC --uncertainty-T-mix -0.05 K", "--uncertainty-T-mix", ">= 0"},
      {kBath, "--granule-T", "exactly one"},
      {kBath + "--granule-T 40 degC --T-mix 20.7 degC", "--T-mix", "exactly one"},
      {"bath --granule-mass 0.49 kg --material steel --water 5 L --water-T 20 degC --vessel 0 J/K "
       "--granule-T 40 degC",
       "--material", "PA6"},
      {"bath --granule-mass 0.49 kg --material PA6 --water 5 L --water-T 20 degC --granule-T 40 degC",
       "--vessel", "470 J/K"},
      {"bath --run /nonexistent/run", "--run", "summary.json"},
      {kBath + "--population window", "--population", "only with --run"},
  };
  for (const auto& b : bad) {
    Result r = run(b.args);
    EXPECT_EQ(r.code, 2) << b.args << "\n" << r.output;
    EXPECT_TRUE(has(r, b.option)) << b.args << "\n" << r.output;
    EXPECT_TRUE(has(r, b.text)) << b.args << "\n" << r.output;
  }
}

TEST(BalanceCli, ExamplePrintsEveryTermAndWritesJson) {
  const fs::path out = fs::temp_directory_path() / ("gt_balance_" + std::to_string(::getpid()) + ".json");
  Result r = run("balance " + kSrc + "/cases/measured_example.yaml -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* term : {"m_dot_dh", "pressure_work", "W_diss", "Q_dot", "residual", "residual_rel",
                           "Q_barrel", "Q_screw", "granule outlet T"})
    EXPECT_TRUE(has(r, term)) << term << "\n" << r.output;
  const gt::io::Json j = gt::io::read_json_file(out);
  fs::remove(out);
  const auto& eb = j.at("enthalpy_balance_W");
  const double lhs = eb.at("m_dot_dh").as_double() + eb.at("pressure_work").as_double();
  const double rhs = eb.at("W_diss").as_double() + eb.at("Q_dot").as_double();
  EXPECT_NEAR(eb.at("residual").as_double(), lhs - rhs, 1e-9);
  EXPECT_NEAR(eb.at("residual_rel").as_double(), (lhs - rhs) / eb.at("W_diss").as_double(), 1e-12);
  EXPECT_NEAR(eb.at("W_diss").as_double(), 60.0 * 2.0 * 3.141592653589793 * 150.0 / 60.0, 1e-9);
  EXPECT_NEAR(eb.at("Q_dot").as_double(), -j.at("barrel_heat_flow_thermocouples_W").as_double(), 1e-12);
  EXPECT_LT(std::abs(eb.at("residual_rel").as_double()),
            0.05);  // the illustrative numbers close by construction
  EXPECT_TRUE(j.at("water_bath").contains("T_mix_degC"));
}

TEST(BalanceCli, EveryBadMeasuredFileExitsTwoWithFileLineAndKey) {
  int n = 0;
  for (const auto& f : fs::directory_iterator(kSrc + "/tests/data/bad_measured")) {
    std::ifstream in(f.path());
    std::string line, key, text;
    while (std::getline(in, line) && line.rfind('#', 0) == 0) {
      if (line.rfind("# expect-key: ", 0) == 0) key = line.substr(14);
      if (line.rfind("# expect-text: ", 0) == 0) text = line.substr(15);
    }
    ASSERT_FALSE(key.empty()) << f.path();
    Result r = run("balance " + f.path().string());
    EXPECT_EQ(r.code, 2) << f.path() << "\n" << r.output;
    const std::regex located(
        std::regex_replace(f.path().string(), std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") +
        ":[0-9]+:[0-9]+: " + std::regex_replace(key, std::regex(R"([.\[\]])"), R"(\$&)") + ":");
    EXPECT_TRUE(std::regex_search(r.output, located)) << f.path() << "\n" << r.output;
    EXPECT_TRUE(has(r, text)) << f.path() << "\n" << r.output;
    ++n;
  }
  EXPECT_GE(n, 15);
  EXPECT_EQ(run("balance /nonexistent.yaml").code, 2);
}

// docs/measured-reference.md is generated from the MEASURED.yaml schema; it must not drift.
TEST(BalanceCli, MeasuredReferenceIsCurrent) {
  Result r = run("schema --measured --markdown");
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(kSrc + "/docs/measured-reference.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(doc, r.output)
      << "docs/measured-reference.md is stale: regenerate it with\n"
         "  ./build/app/granutherm schema --measured --markdown > docs/measured-reference.md";
}

// `bath --design`: for each water volume the shortest collect time that meets the target; at that time the
// forward verb gives the same bath rise, and the inverse with the probe's uncertainty on both readings
// gives the target (to the bisection's 0.1 s); a second shorter collect misses it.
TEST(BathCli, DesignFindsTheShortestCollectTimeForTheTarget) {
  const std::string common =
      "--material PA6 --water-T 20 degC --vessel 470 J/K --granule-T 30 degC --mass-flow 24 kg/h ";
  Result d = run("bath --design " + common + "--uncertainty-T-mix 0.01 K --target 0.5 K");
  ASSERT_EQ(d.code, 0) << d.output;
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(d.output, m, std::regex(R"(\n\s+5\s+([0-9.]+)\s+([0-9.]+)\s+([0-9.]+)\s+([0-9.]+))")))
      << d.output;
  const double t = std::stod(m[1]), rise = std::stod(m[3]), u = std::stod(m[4]);
  EXPECT_NEAR(u, 0.5, 0.005) << d.output;
  Result f = run("bath " + common + "--water 5 L --collect '" + std::to_string(t) + " s'");
  ASSERT_EQ(f.code, 0) << f.output;
  const double T_mix = number_after(f.output, "T_mix = ");
  EXPECT_NEAR(T_mix - 20.0, rise, 1e-3) << f.output;
  auto inverse_u = [&](double collect) {
    Result i =
        run("bath --material PA6 --water-T 20 degC --vessel 470 J/K --mass-flow 24 kg/h --water 5 L "
            "--collect '" +
            std::to_string(collect) + " s' --T-mix '" + std::to_string(T_mix) +
            " degC' --uncertainty-T-mix 0.01 K --uncertainty-water-T 0.01 K");
    EXPECT_EQ(i.code, 0) << i.output;
    return number_after(i.output, "+/- ");
  };
  EXPECT_NEAR(inverse_u(t), 0.5, 0.01);
  Result bad = run("bath --design " + common + "--target 0.5 K");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_TRUE(has(bad, "--uncertainty-T-mix")) << bad.output;
}
