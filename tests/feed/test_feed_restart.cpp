// SPDX-License-Identifier: MIT
// Checkpoint/restart of a feed-section run through the binary (docs/restart.md), on the tiny feed section
// (tests/data/cases/tiny_screw.yaml, shortened): a run to T/2 continued from its end checkpoint to T
// (feed_run.duration extended by --set) gives the answers and the outlet log of a straight run to T, bit
// for bit; SIGTERM mid-run exits 130 with a checkpoint, and its continuation gives the straight run's
// answers too; a checkpoint of another case is refused (exit 2) naming the key that differs; a run with
// multi-sphere pellets continues bit for bit too, and so does a run with heat (the thermal network, the
// integrator's energy account, the thermocouples and the pending heat are in the checkpoint); a checkpoint of
// an older format version is refused naming both versions; SIGKILL at a random moment leaves a run.h5 that
// opens and a checkpoint whose continuation gives the straight run's answers; the guards and the output
// intervals may change at a restart.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <thread>

#include "granutherm/io/h5.hpp"
#include "granutherm/io/json.hpp"
#include "support/feed_summary.hpp"
#include "support/run_binary.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kCase = std::string(GT_SOURCE_DIR) + "/tests/data/cases/tiny_screw.yaml";
const std::string kBin = std::string(GT_BINARY_DIR) + "/app/granutherm";
// T = 160 ms, measuring from 60 ms; the granules leave from ~140 ms on, so the part run ends at 150 ms,
// within the measurement window and with departures on both sides of its checkpoint (~10 s in all).
const std::string kShort = "--set 'feed_run.measure_after=60 ms' --set 'output.frame_interval=10 ms'";
const std::string kFull = kShort + " --set 'feed_run.duration=160 ms'";
const std::string kPart = kShort + " --set 'feed_run.duration=150 ms'";
const std::string kTiny = "--set 'feed_run.measure_after=1 ms'";

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("gt_test_restart_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  return p;
}

gt::test::Result run(const fs::path& out, const std::string& extra, const std::string& case_file = kCase,
                     int threads = 1) {
  return gt::test::run_granutherm("run " + case_file + " -o " + out.string() + " -j " +
                                  std::to_string(threads) + " -q " + extra);
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string answers(const fs::path& out, bool extended) {
  return gt::test::comparable_summary(out, extended);
}

void expect_same_answers(const fs::path& straight, const fs::path& continued, bool extended) {
  const gt::io::Json a = gt::io::read_json_file(straight / "summary.json");
  const gt::io::Json b = gt::io::read_json_file(continued / "summary.json");
  // the headline numbers, bitwise (named, for a readable failure) ...
  for (const char* k : {"throughput_kg_per_h", "torque_Nm", "drive_power_W", "simulated_time_s"})
    EXPECT_EQ(a.at(k).as_double(), b.at(k).as_double()) << k;
  for (const char* k : {"count", "inserted", "left", "initial_fill"})
    EXPECT_EQ(a.at("granules").at(k).as_int(), b.at("granules").at(k).as_int()) << k;
  for (const auto& [k, v] : a.at("energy_ledger_J").as_object())
    EXPECT_EQ(v.as_double(), b.at("energy_ledger_J").at(k).as_double()) << k;
  // ... and everything else
  EXPECT_EQ(answers(straight, extended), answers(continued, extended));
  const std::string log = text_of(straight / "outlet_granules.csv");
  EXPECT_GT(std::count(log.begin(), log.end(), '\n'), 1) << "nothing left the outlet: a weak test";
  EXPECT_EQ(log, text_of(continued / "outlet_granules.csv"));
}

// The straight run of kFull (and one more --set unless empty) in a child process, to be signalled.
pid_t spawn_full_run(const std::string& case_file, const fs::path& out, const std::string& extra_set) {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  const std::string o = out.string();
  const char* extra = extra_set.empty() ? nullptr : "--set";
  execl(kBin.c_str(), kBin.c_str(), "run", case_file.c_str(), "-o", o.c_str(), "-j", "1", "-q", "--set",
        "feed_run.measure_after=60 ms", "--set", "output.frame_interval=10 ms", "--set",
        "feed_run.duration=160 ms", extra, extra_set.c_str(), static_cast<char*>(nullptr));
  _exit(127);
}

}  // namespace

TEST(FeedRestart, ExtendedRunContinuesBitIdentically) {
  const fs::path straight = scratch("straight"), part = scratch("part");
  ASSERT_EQ(run(straight, kFull).code, 0);
  const gt::test::Result h = run(part, kPart);
  ASSERT_EQ(h.code, 0) << h.output;
  ASSERT_TRUE(fs::exists(part / "checkpoint.bin"));  // written at the end of every run
  // granules left before the checkpoint too (the log across the restart is tested)
  const std::string before = text_of(part / "outlet_granules.csv");
  EXPECT_GT(std::count(before.begin(), before.end(), '\n'), 1) << before;
  EXPECT_EQ(text_of(straight / "outlet_granules.csv").rfind(before, 0), 0u);
  const gt::test::Result r = run(part, kFull + " --restart " + (part / "checkpoint.bin").string());
  ASSERT_EQ(r.code, 0) << r.output;
  expect_same_answers(straight, part, true);
  fs::remove_all(straight), fs::remove_all(part);
}

// The same with multi-sphere pellets (tests/data/cases/tiny_screw_pellets.yaml): the rigid bodies, their
// pending removals and the pellet ids continue bit for bit (T = 160 ms, the part run to 120 ms; pellets leave
// from ~70 ms on).
TEST(FeedRestart, PelletRunContinuesBitIdentically) {
  const std::string pellets = std::string(GT_SOURCE_DIR) + "/tests/data/cases/tiny_screw_pellets.yaml";
  const std::string full = kShort + " --set 'feed_run.duration=160 ms'";
  const std::string part_run = kShort + " --set 'feed_run.duration=120 ms'";
  const fs::path straight = scratch("pellets_straight"), part = scratch("pellets_part");
  ASSERT_EQ(run(straight, full, pellets).code, 0);
  const gt::test::Result h = run(part, part_run, pellets);
  ASSERT_EQ(h.code, 0) << h.output;
  const std::string before = text_of(part / "outlet_granules.csv");
  EXPECT_GT(std::count(before.begin(), before.end(), '\n'), 1) << before;
  const gt::test::Result r = run(part, full + " --restart " + (part / "checkpoint.bin").string(), pellets);
  ASSERT_EQ(r.code, 0) << r.output;
  expect_same_answers(straight, part, true);
  fs::remove_all(straight), fs::remove_all(part);
}

// The same with the outlet plate (tests/data/cases/tiny_screw_plate.yaml): the plate's position, velocity,
// servo target and stops and the window's plate statistics continue bit for bit (T = 300 ms, the part run to
// 299 ms; granules leave through the gap at ~298 and ~300 ms).
TEST(FeedRestart, PlateRunContinuesBitIdentically) {
  const std::string plate = std::string(GT_SOURCE_DIR) + "/tests/data/cases/tiny_screw_plate.yaml";
  const std::string full = "--set 'output.frame_interval=50 ms'";
  const std::string part_run = full + " --set 'feed_run.duration=299 ms'";
  const fs::path straight = scratch("plate_straight"), part = scratch("plate_part");
  ASSERT_EQ(run(straight, full, plate).code, 0);
  const gt::test::Result h = run(part, part_run, plate);
  ASSERT_EQ(h.code, 0) << h.output;
  const std::string before = text_of(part / "outlet_granules.csv");
  EXPECT_GT(std::count(before.begin(), before.end(), '\n'), 1) << before;
  const gt::test::Result r = run(part, full + " --restart " + (part / "checkpoint.bin").string(), plate);
  ASSERT_EQ(r.code, 0) << r.output;
  expect_same_answers(straight, part, true);
  fs::remove_all(straight), fs::remove_all(part);
}

// A run with heat (tests/data/cases/tiny_screw_heat.yaml: coupled granules, barrel with cooling bores,
// thermocouples, the bridge at the end): the temperatures of the outlet log, the barrel field, the bridge's
// history and every answer continue bit for bit.
TEST(FeedRestart, HeatRunContinuesBitIdentically) {
  const std::string heat = std::string(GT_SOURCE_DIR) + "/tests/data/cases/tiny_screw_heat.yaml";
  const fs::path straight = scratch("heat_straight"), part = scratch("heat_part");
  ASSERT_EQ(run(straight, kFull, heat).code, 0);
  const gt::test::Result h = run(part, kPart, heat);
  ASSERT_EQ(h.code, 0) << h.output;
  ASSERT_TRUE(fs::exists(part / "checkpoint.bin"));
  const gt::test::Result r = run(part, kFull + " --restart " + (part / "checkpoint.bin").string(), heat);
  ASSERT_EQ(r.code, 0) << r.output;
  expect_same_answers(straight, part, true);
  for (const char* f : {"channel_temperature.csv", "barrel_temperature.csv", "bridge_history.csv"})
    EXPECT_EQ(text_of(straight / f), text_of(part / f)) << f;
  const gt::io::Json s = gt::io::read_json_file(part / "summary.json");
  EXPECT_TRUE(s.contains("granule_outlet_T_mean_degC"));
  fs::remove_all(straight), fs::remove_all(part);
}

// Another thread count on each leg: the uninterrupted run with one thread, the part with two, the
// continuation with three. Every sum is taken in an order that does not depend on the thread count (the
// DEM's and the conduction's per block), so the answers, the temperatures and the outlet log agree bit for
// bit (the heat case: some 300 granules, above the engine's serial threshold of 128).
TEST(FeedRestart, AnotherThreadCountContinuesBitIdentically) {
  const std::string heat = std::string(GT_SOURCE_DIR) + "/tests/data/cases/tiny_screw_heat.yaml";
  const fs::path straight = scratch("threads_straight"), part = scratch("threads_part");
  ASSERT_EQ(run(straight, kFull, heat, 1).code, 0);
  const gt::test::Result h = run(part, kPart, heat, 2);
  ASSERT_EQ(h.code, 0) << h.output;
  const gt::test::Result r = run(part, kFull + " --restart " + (part / "checkpoint.bin").string(), heat, 3);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
  expect_same_answers(straight, part, true);
  for (const char* f : {"channel_temperature.csv", "barrel_temperature.csv"})
    EXPECT_EQ(text_of(straight / f), text_of(part / f)) << f;
  fs::remove_all(straight), fs::remove_all(part);
}

TEST(FeedRestart, SigtermWritesACheckpointAndItsContinuationMatches) {
  const fs::path straight = scratch("sig_straight"), out = scratch("sig");
  ASSERT_EQ(run(straight, kFull).code, 0);
  const pid_t pid = spawn_full_run(kCase, out, "");
  ASSERT_GE(pid, 0);
  // Interrupt once a few frames are out (t >= 20 ms), before the end.
  for (int i = 0; i < 400 && !fs::exists(out / "run.frames" / "000003.h5"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 130);
  ASSERT_TRUE(fs::exists(out / "checkpoint.bin"));
  ASSERT_FALSE(fs::exists(out / "summary.json"));  // it did not run to its end
  const gt::test::Result r = run(out, kFull + " --restart " + (out / "checkpoint.bin").string());
  ASSERT_EQ(r.code, 0) << r.output;
  expect_same_answers(straight, out, false);
  fs::remove_all(straight), fs::remove_all(out);
}

// SIGKILL at a random moment of a run with heat (nothing is flushed, no checkpoint is written on the way
// out): run.h5 still opens with its complete frames, and --restart from the last periodic checkpoint (every
// 10 ms of the 160) gives the uninterrupted run's answers, temperatures and outlet log bit for bit. The
// moment is drawn from the clock (printed; GT_KILL_SEED repeats it).
TEST(FeedRestart, SigkillAtARandomStepLeavesARunThatRestartsBitIdentically) {
  const std::string heat = std::string(GT_SOURCE_DIR) + "/tests/data/cases/tiny_screw_heat.yaml";
  const std::string every = " --set 'numerics.checkpoint_interval=10 ms'";
  const fs::path straight = scratch("kill_straight"), out = scratch("kill");
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run(straight, kFull + every, heat).code, 0);
  const double straight_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const char* given = std::getenv("GT_KILL_SEED");
  const unsigned seed =
      given ? static_cast<unsigned>(std::stoul(given))
            : static_cast<unsigned>(std::chrono::system_clock::now().time_since_epoch().count());
  std::mt19937 rng(seed);
  std::cout << "kill seed " << seed << " (rerun with GT_KILL_SEED=" << seed << ")\n";
  const pid_t pid = spawn_full_run(heat, out, "numerics.checkpoint_interval=10 ms");
  ASSERT_GE(pid, 0);
  // after the first periodic checkpoint, somewhere in the rest of the run (a straight run's length)
  for (int i = 0; i < 3000 && !fs::exists(out / "checkpoint.bin"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const int delay = std::uniform_int_distribution<int>(0, static_cast<int>(0.8 * straight_ms))(rng);
  std::this_thread::sleep_for(std::chrono::milliseconds(delay));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  std::cout << "killed " << delay << " ms after the first checkpoint\n";
  if (WIFEXITED(status)) GTEST_SKIP() << "the run ended before the kill (delay " << delay << " ms)";
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  ASSERT_TRUE(fs::exists(out / "checkpoint.bin"));
  ASSERT_FALSE(fs::exists(out / "summary.json"));
  {  // run.h5 opens and lists its complete frames
    gt::io::h5::File f((out / "run.h5").string(), gt::io::h5::File::Mode::kReadOnly);
    EXPECT_GE(f.root().open_group("frames").read_int_attribute("frame_count"), 1);
  }
  const gt::test::Result r =
      run(out, kFull + every + " --restart " + (out / "checkpoint.bin").string(), heat);
  ASSERT_EQ(r.code, 0) << r.output;
  expect_same_answers(straight, out, false);
  for (const char* f : {"channel_temperature.csv", "barrel_temperature.csv", "bridge_history.csv"})
    EXPECT_EQ(text_of(straight / f), text_of(out / f)) << f;
  fs::remove_all(straight), fs::remove_all(out);
}

// What changes no state may change at a restart: the guards (what stops a run, what is a pinch), the
// output intervals. The answers are the same as the straight run's, bit for bit, but for the pinch block,
// which now counts from the new level.
TEST(FeedRestart, GuardsAndOutputIntervalsMayChangeAtARestart) {
  const fs::path straight = scratch("guard_straight"), part = scratch("guard_part");
  ASSERT_EQ(run(straight, kFull).code, 0);
  ASSERT_EQ(run(part, kPart).code, 0);
  const std::string changed =
      " --set numerics.dem.max_overlap_fraction=0.9 --set numerics.dem.pinch_overlap_fraction=0.25 --set "
      "numerics.dem.max_energy_error=0.05 --set 'output.timeseries_interval=2 ms' --set "
      "'output.frame_interval=5 "
      "ms' --set 'output.thermo_interval=0.5 s'";
  const gt::test::Result r = run(part, kFull + changed + " --restart " + (part / "checkpoint.bin").string());
  ASSERT_EQ(r.code, 0) << r.output;
  gt::io::Json s = gt::io::read_json_file(part / "summary.json");
  EXPECT_EQ(s.at("feed_section").at("pinches").at("above_fraction_of_radius").as_double(), 0.25);
  EXPECT_EQ(s.at("feed_section").at("pinches").at("stop_fraction_of_radius").as_double(), 0.9);
  const gt::io::Json a = gt::io::read_json_file(straight / "summary.json");
  for (const char* k : {"throughput_kg_per_h", "torque_Nm", "drive_power_W"})
    EXPECT_EQ(a.at(k).as_double(), s.at(k).as_double()) << k;
  EXPECT_EQ(text_of(straight / "outlet_granules.csv"), text_of(part / "outlet_granules.csv"));
  // a key that changes the state is still refused, naming the rule
  const gt::test::Result no = run(
      part, kFull + " --set 'outlet.back_pressure=0.02 bar' --restart " + (part / "checkpoint.bin").string());
  EXPECT_EQ(no.code, 2) << no.output;
  EXPECT_NE(no.output.find("numerics.dem.pinch_overlap_fraction"), std::string::npos) << no.output;
  fs::remove_all(straight), fs::remove_all(part);
}

TEST(FeedRestart, CheckpointOfAnotherCaseIsRefusedNamingTheKey) {
  const fs::path out = scratch("other"), again = scratch("other_again");
  ASSERT_EQ(run(out, kTiny + " --set 'feed_run.duration=2 ms'").code, 0);
  const std::string ckpt = (out / "checkpoint.bin").string();
  const gt::test::Result r =
      run(again,
          kTiny + " --set 'feed_run.duration=4 ms' --set 'outlet.back_pressure=0.02 bar' --restart " + ckpt);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("outlet.back_pressure"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("0.01 bar"), std::string::npos) << r.output;  // the checkpoint's value
  EXPECT_FALSE(fs::exists(again / "summary.json"));
  // not a checkpoint at all
  const gt::test::Result n = run(again, kTiny + " --set 'feed_run.duration=4 ms' --restart " + kCase);
  EXPECT_EQ(n.code, 2) << n.output;
  EXPECT_NE(n.output.find("--restart"), std::string::npos) << n.output;
  fs::remove_all(out), fs::remove_all(again);
}

// A checkpoint of the previous format (version 4, before the FeedState part had its own header) is refused
// with exit 2, naming both versions: its version is patched into a checkpoint of this build.
TEST(FeedRestart, CheckpointOfAnOlderFormatIsRefusedNamingTheVersions) {
  const fs::path out = scratch("old"), again = scratch("old_again");
  ASSERT_EQ(run(out, kTiny + " --set 'feed_run.duration=2 ms'").code, 0);
  const fs::path ckpt = out / "checkpoint.bin";
  {
    std::fstream f(ckpt, std::ios::in | std::ios::out | std::ios::binary);
    const uint32_t v4 = 4;
    f.seekp(8);  // after the magic "GTFEEDCK"
    f.write(reinterpret_cast<const char*>(&v4), sizeof v4);
    ASSERT_TRUE(f.good());
  }
  const gt::test::Result r = run(again, kTiny + " --set 'feed_run.duration=4 ms' --restart " + ckpt.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("format version 4, this build reads version 6"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--restart"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(again / "summary.json"));
  fs::remove_all(out), fs::remove_all(again);
}
