// SPDX-License-Identifier: MIT
// One plan's output folder OUT (docs/doe.md):
//   plan.yaml          the resolved plan
//   design.json        factors, design, and per point: coded and physical values, the overrides, the
//                      block-flow baseline where the base case is a screw case
//   design.csv         the same points as a table
//   cases/NNN.yaml     one fully resolved case per point (runs as it is: granutherm run cases/NNN.yaml)
//   jobs.txt           one shell line per point, run from anywhere: the exact `granutherm run` command,
//                      its log in logs/NNN.log, its exit code in status/NNN.exit
//   jobs_pending.txt   the lines of the points not finished yet (for GNU parallel and Slurm resumes)
//   slurm_array.sh     a Slurm job array over a job list
//   points/NNN/        the run's output (run.h5, run.xmf, summary.json)
//   status.json        finished / failed / pending points, refreshed by every `granutherm doe` call
//   fit.json, fit_<response>.json   the fits
// A point is finished when points/NNN/summary.json exists, failed when status/NNN.exit holds a code other
// than 0 and 130 (130: interrupted, pending again), pending otherwise (so removing points/NNN runs it again).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "granutherm/doe/fit.hpp"
#include "granutherm/doe/plan.hpp"
#include "granutherm/io/json.hpp"

namespace gt::doe {

struct StudyPoint {
  std::string id;  ///< "001"
  Point coded;
  std::vector<double> physical;  ///< per factor, in its unit
  int replicate = 0;             ///< 0: the first run of this coded point
  std::vector<config::Override> overrides;
  std::string case_yaml;  ///< the resolved case
  /// plan.warm_start: the points it may start from, nearest first (coded distance; those that differ from
  /// it in operating-point keys only, config::warm_start_may_change); empty for a replicate after the first
  std::vector<std::string> warm_from;
  io::Json block_flow;  ///< null where the base case is no screw case
};

struct Study {
  Plan plan;
  CodedDesign design;
  std::vector<StudyPoint> points;
  std::filesystem::path out;  ///< absolute
};

/// Builds and resolves every point's case (each through the full case validation). Throws ConfigError
/// naming the plan, the point and its coded values where a point's case is invalid.
Study prepare_study(const Plan& plan, const std::filesystem::path& out);

/// Writes the folder (see above). An OUT that holds a different design is refused (ConfigError); the same
/// design is kept with its results (writing is idempotent). `granutherm` is the binary the job lines call.
void write_study(const Study& study, const std::string& granutherm);

/// The shell line of one point (POSIX sh): cd OUT && granutherm run cases/NNN.yaml -o points/NNN -q
/// > logs/NNN.log 2>&1; rc=$?; echo $rc > status/NNN.exit; exit $rc. Threads: OMP_NUM_THREADS.
std::string job_line(const std::filesystem::path& out, const std::string& granutherm, const std::string& id,
                     bool warm_start = false);

enum class PointState { pending, finished, failed };
const char* to_string(PointState s);
struct PointStatus {
  std::string id;
  PointState state = PointState::pending;
  int exit_code = -1;  ///< from status/NNN.exit; -1 where none
};
std::vector<PointStatus> scan_status(const Study& study);

/// Writes status.json and jobs_pending.txt (pending points, and failed ones with `retry_failed`).
void write_status(const Study& study, const std::vector<PointStatus>& status, bool retry_failed);

/// One fitted response: the fit and its JSON (the form of fit.json).
struct ResponseFit {
  std::string response;
  std::filesystem::path file;
  Fit fit;
  int points_used = 0;
  io::Json json;
};

/// Fits every response of the plan over the finished points and writes fit.json (primary) and
/// fit_<response>.json. Throws ConfigError (located at the plan's fit keys) where the responses are
/// missing from the summaries or too few points are finished.
std::vector<ResponseFit> fit_study(const Study& study);

/// A number in a summary.json by dotted path ("power_by_partner_W.barrel"); throws IoError if absent.
double summary_number(const io::Json& summary, const std::string& path);

}  // namespace gt::doe
