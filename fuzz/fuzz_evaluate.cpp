// Fuzz target: the time arguments of `plnav evaluate` (--from / --to: WEEK:TOW or seconds after
// the first epoch, apps/plnav/cmd_evaluate.cpp). The mutated file's first line is passed as
// --from and its second as --to to the sanitizer build's plnav, evaluating the corpus' LS
// positions against its truth. Verdicts (fuzz/driver.hpp): exit 0 is ok; a non-zero exit whose
// message names --from, --to or the time range is an input error; any other message is
// unnamed; a signal (a sanitizer report aborts: ASAN_OPTIONS/UBSAN_OPTIONS abort_on_error=1 in
// scripts/fuzz.sh) is a crash of this driver too (SIGABRT keeps the input).
#include <spawn.h>
#include <sys/wait.h>

#include <fcntl.h>

#include <csignal>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "driver.hpp"
#include "plnav/core/error.hpp"

extern char** environ;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream is(path, std::ios::binary);
  std::stringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

void evaluate_times(const std::string& path) {
  std::istringstream is(slurp(path));
  std::string from, to;
  std::getline(is, from);
  std::getline(is, to);
  from = from.substr(0, from.find('\0'));  // argv strings end at a NUL byte
  to = to.substr(0, to.find('\0'));
  const std::string c = plnav::fuzz::source_path("fuzz/corpus/parking_lot/");
  const std::string exe = std::string(PLNAV_BINARY_DIR) + "/plnav";
  const std::string log = path + ".log";
  std::vector<std::string> args = {exe,          "evaluate", "--truth", c + "truth.csv", "--est",
                                   c + "ls.csv", "--from",   from,      "--to",          to};
  std::vector<char*> argv;
  for (std::string& a : args)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + exe);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  const std::string text = slurp(log);
  if (WIFSIGNALED(status)) {
    std::fprintf(stderr, "plnav evaluate died of signal %d:\n%s\n", WTERMSIG(status), text.c_str());
    std::raise(SIGABRT);  // the driver keeps the input as a crash
  }
  if (WEXITSTATUS(status) == 0) return;
  if (text.find("--from") != std::string::npos || text.find("--to") != std::string::npos)
    throw plnav::InputError(path, 0, text);
  throw std::runtime_error(text);
}

}  // namespace

int main(int argc, char** argv) {
  using plnav::fuzz::source_path;
  const std::vector<plnav::fuzz::Target> targets = {
      {"evaluate_time",
       "times.txt",
       {source_path("fuzz/corpus/evaluate_time/from_to.txt"),
        source_path("fuzz/corpus/evaluate_time/seconds_week.txt")},
       evaluate_times},
  };
  return plnav::fuzz::run_fuzz_main(argc, argv, targets);
}
