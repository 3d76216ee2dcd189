// SPDX-License-Identifier: MIT
// The local runner (runner.hpp). Each point runs its job-list line through /bin/sh, exactly as GNU
// parallel or a Slurm array task would; the runner only chooses which lines, how many at a time and
// OMP_NUM_THREADS. The loop:
//   1. start lines while fewer than J run (each in its own process group);
//   2. poll for ended children every 0.1 s (so a stop request is seen at once);
//   3. on SIGINT/SIGTERM: start nothing more, send SIGTERM to the running groups, wait for them.
#include "granutherm/doe/runner.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <deque>
#include <map>
#include <thread>

#include "granutherm/common/signals.hpp"

extern char** environ;

namespace gt::doe {

namespace fs = std::filesystem;

namespace {

// Environment of the children: ours with OMP_NUM_THREADS replaced (built before fork: the child only
// calls async-signal-safe functions).
std::vector<std::string> child_environment(int threads) {
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e)
    if (std::strncmp(*e, "OMP_NUM_THREADS=", 16) != 0) env.emplace_back(*e);
  env.push_back("OMP_NUM_THREADS=" + std::to_string(threads));
  return env;
}

std::vector<char*> pointers(std::vector<std::string>& v) {
  std::vector<char*> p;
  for (auto& s : v) p.push_back(s.data());
  p.push_back(nullptr);
  return p;
}

pid_t spawn(const char* path, std::vector<std::string> argv, std::vector<std::string> env, bool own_group,
            bool search_path) {
  std::vector<char*> a = pointers(argv), e = pointers(env);
  std::fflush(nullptr);  // what we printed comes before what the child prints
  const pid_t pid = fork();
  if (pid == 0) {
    if (own_group) setpgid(0, 0);
    if (search_path)
      execvp(path, a.data());
    else
      execve(path, a.data(), e.data());
    _exit(127);
  }
  if (pid > 0 && own_group) setpgid(pid, pid);  // also from the parent: no race with an early kill
  return pid;
}

int exit_code_of(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

}  // namespace

int run_program(const std::vector<std::string>& argv) {
  if (argv.empty()) return -1;
  const pid_t pid = spawn(argv[0].c_str(), argv, {}, false, true);
  if (pid < 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return exit_code_of(status);
}

RunReport run_points(const Study& study, const std::string& granutherm, const RunnerOptions& options,
                     const PointDone& on_done) {
  RunReport report;
  std::vector<PointStatus> status = scan_status(study);
  std::deque<size_t> queue;
  for (size_t r = 0; r < status.size(); ++r) {
    if (status[r].state == PointState::finished)
      ++report.skipped_finished;
    else if (status[r].state == PointState::failed && !options.retry_failed)
      ++report.skipped_failed;
    else
      queue.push_back(r);
  }
  const int total = static_cast<int>(queue.size());
  const std::vector<std::string> env = child_environment(std::max(1, options.threads));
  struct Running {
    size_t index;
    std::chrono::steady_clock::time_point start;
  };
  std::map<pid_t, Running> running;
  gt::install_stop_handlers();
  bool forwarded = false;
  int done = 0;
  while (!queue.empty() || !running.empty()) {
    // 1. Start.
    while (!gt::stop_requested() && !queue.empty() &&
           static_cast<int>(running.size()) < std::max(1, options.concurrent)) {
      const size_t r = queue.front();
      queue.pop_front();
      const std::string& id = study.points[r].id;
      std::error_code ec;
      fs::remove(study.out / "status" / (id + ".exit"), ec);  // a stale code must not outlive this try
      const pid_t pid =
          spawn("/bin/sh", {"sh", "-c", job_line(study.out, granutherm, id, study.plan.warm_start)}, env,
                /*own_group=*/true, false);
      if (pid < 0)
        throw std::runtime_error(std::string("cannot start a point: fork: ") + std::strerror(errno));
      running[pid] = Running{r, std::chrono::steady_clock::now()};
      ++report.started;
    }
    if (gt::stop_requested()) {
      queue.clear();
      if (!forwarded)
        for (const auto& [pid, run] : running) kill(-pid, SIGTERM);
      forwarded = true;
    }
    if (running.empty()) break;
    // 2. Wait.
    int st = 0;
    const pid_t pid = waitpid(-1, &st, WNOHANG);
    if (pid == 0 || (pid < 0 && errno == EINTR)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    if (pid < 0) break;  // ECHILD: nothing left
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const size_t r = it->second.index;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.start).count();
    running.erase(it);
    PointStatus ps = scan_status(study)[r];
    if (ps.exit_code < 0) ps.exit_code = exit_code_of(st);  // the shell died before it wrote the code
    status[r] = ps;
    if (ps.state == PointState::finished) ++report.finished;
    if (ps.state == PointState::failed) ++report.failed;
    ++done;
    if (on_done) on_done(ps, wall, done, total);
  }
  report.interrupted = gt::stop_requested();
  report.status = scan_status(study);
  return report;
}

}  // namespace gt::doe
