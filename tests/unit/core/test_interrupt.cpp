// Requirement: SIGINT or SIGTERM during any stage of `peribeam run` stops the run within a second,
// leaves no output folder behind that the run created, names the stage, and ends the process by
// the signal (a shell's 130 / 143).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "tests/support/test_support.hpp"

extern char** environ;

namespace {

struct Stopped {
  int signal = 0;        ///< the signal that ended the process (0: it exited)
  double seconds = 0;    ///< from the signal to the end of the process
  std::string err;       ///< stderr
  bool reached = false;  ///< the stage line appeared before the process ended
};

/// Starts `peribeam run -v` on the notched PD block, sends `sig` once stderr says `stage NAME`
/// started, and waits for the end.
Stopped interrupt_at(const std::string& stage, int sig, const std::filesystem::path& out) {
  int fds[2];
  EXPECT_EQ(pipe(fds), 0);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 2);
  posix_spawn_file_actions_addclose(&fa, fds[0]);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  const std::string scene = peribeam::test::source_path("share/scenes/pd_notched_block.yaml").string();
  std::vector<std::string> args{PERIBEAM_BINARY, "run",   "-v",        "--no-progress", scene, "-o",
                                out.string(),    "--set", "outputs=[]"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // Default dispositions in the child, whatever the test runner ignores.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t def;
  sigemptyset(&def);
  sigaddset(&def, SIGINT);
  sigaddset(&def, SIGTERM);
  posix_spawnattr_setsigdefault(&attr, &def);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, PERIBEAM_BINARY, &fa, &attr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  close(fds[1]);
  Stopped s;
  FILE* err = fdopen(fds[0], "r");
  char line[4096];
  const std::string wanted = "stage " + stage + "\n";
  std::chrono::steady_clock::time_point sent;
  while (std::fgets(line, sizeof line, err)) {
    s.err += line;
    if (!s.reached && wanted == line) {
      s.reached = true;
      sent = std::chrono::steady_clock::now();
      kill(pid, sig);
    }
  }
  std::fclose(err);
  int status = 0;
  waitpid(pid, &status, 0);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  s.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  return s;
}

}  // namespace

TEST(Interrupt, SigintMidAssemblyStopsAtOnceAndRemovesTheOutputFolder) {
  auto dir = peribeam::test::temp_dir("interrupt");
  const auto s = interrupt_at("assemble", SIGINT, dir / "out");
  ASSERT_TRUE(s.reached) << s.err;
  EXPECT_EQ(s.signal, SIGINT) << s.err;
  EXPECT_LT(s.seconds, 1.0);
  EXPECT_NE(s.err.find("interrupted by SIGINT during stage 'assemble'"), std::string::npos) << s.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  std::filesystem::remove_all(dir);
}

TEST(Interrupt, SigtermMidSolveStopsAtOnceAndRemovesTheOutputFolder) {
  auto dir = peribeam::test::temp_dir("interrupt");
  const auto s = interrupt_at("solve", SIGTERM, dir / "out");
  ASSERT_TRUE(s.reached) << s.err;
  EXPECT_EQ(s.signal, SIGTERM) << s.err;
  EXPECT_LT(s.seconds, 1.0);
  EXPECT_NE(s.err.find("interrupted by SIGTERM during stage 'solve'"), std::string::npos) << s.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  std::filesystem::remove_all(dir);
}

TEST(Interrupt, AnExistingOutputFolderIsLeftInPlace) {
  // The run did not create it, so it is not the run's to remove.
  auto dir = peribeam::test::temp_dir("interrupt");
  std::filesystem::create_directories(dir / "out");
  peribeam::test::write_text(dir / "out" / "mine.txt", "kept\n");
  const auto s = interrupt_at("assemble", SIGINT, dir / "out");
  ASSERT_TRUE(s.reached) << s.err;
  EXPECT_EQ(s.signal, SIGINT);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "mine.txt"));
  std::filesystem::remove_all(dir);
}
