// No lost work: `multinav train` stopped by SIGTERM or SIGINT finishes its current generation,
// leaves a complete checkpoint and exits with 128 + signal; stopped by SIGKILL, it leaves the last
// complete checkpoint (written atomically). Resuming either gives the same network file, byte for
// byte, as a training that was never interrupted.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "process_util.hpp"

namespace multinav::test {
namespace {

const std::string kExe = MULTINAV_EXE;

// A generation takes about a millisecond here (tens under ASan), so a training may finish before
// the signal arrives; then the attempt is repeated with four times the generations. No timing is
// asserted: only that some attempt was interrupted, and what the interrupted one left.
std::vector<std::string> train_args(const std::string& out, int generations) {
  return {kExe,        "train", "--scenes",      "2",
          "--robots",  "6",     "--population",  "10",
          "--seed",    "11",    "--generations", std::to_string(generations),
          "--threads", "1",     "--quiet",       "--out",
          out};
}

class Signals : public ::testing::Test {
 protected:
  /// Starts a training with a checkpoint, waits for its first checkpoint, sends `sig`, and
  /// returns the exit status.
  int interrupt(int sig, int generations, const std::string& out, const std::string& checkpoint) {
    fs::remove(out);
    fs::remove(checkpoint);
    std::vector<std::string> args = train_args(out, generations);
    args.push_back("--checkpoint");
    args.push_back(checkpoint);
    const pid_t pid = spawn(args, dir_ / "stdout.txt", dir_ / "stderr.txt");
    // Poll, without a deadline of our own (ctest's timeout covers a hang), for the checkpoint.
    while (!fs::exists(checkpoint)) {
      int wstatus = 0;
      if (::waitpid(pid, &wstatus, WNOHANG) == pid) {
        ADD_FAILURE() << "training ended before its first checkpoint: "
                      << read_all(dir_ / "stderr.txt");
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ::kill(pid, sig);
    return wait_status(pid);
  }

  /// Interrupts trainings of growing length until one is stopped by `sig`; returns its length.
  int interrupt_some(int sig, const std::string& out, const std::string& checkpoint) {
    for (int generations = 300; generations <= 300 * 64; generations *= 4) {
      const int status = interrupt(sig, generations, out, checkpoint);
      if (status != 0) {
        EXPECT_EQ(status, 128 + sig) << read_all(dir_ / "stderr.txt");
        return generations;
      }
    }
    ADD_FAILURE() << "every training finished before the signal arrived; nothing was tested";
    return 0;
  }

  /// The network of an uninterrupted training of that length.
  std::string reference(int generations) {
    const std::string out = dir_ / "reference.json";
    const ProcessResult r = run_process(train_args(out, generations), dir_.path());
    EXPECT_EQ(r.status, 0) << r.err;
    return read_all(out);
  }

  void resume(const std::string& checkpoint) {
    const ProcessResult r =
        run_process({kExe, "train", "--resume", checkpoint, "--quiet"}, dir_.path());
    EXPECT_EQ(r.status, 0) << r.err;
  }

  ProcessTempDir dir_;
};

TEST_F(Signals, SigtermAndSigintFinishTheGenerationAndResumeToTheSameNetwork) {
  for (int sig : {SIGTERM, SIGINT}) {
    SCOPED_TRACE("signal " + std::to_string(sig));
    const std::string out = dir_ / "net.json", cp = dir_ / "cp.json";
    const int generations = interrupt_some(sig, out, cp);
    ASSERT_GT(generations, 0);
    EXPECT_NE(read_all(dir_ / "stderr.txt").find("resume with: multinav train --resume"),
              std::string::npos)
        << read_all(dir_ / "stderr.txt");
    EXPECT_FALSE(fs::exists(out)) << "an interrupted training must not write its final network";
    resume(cp);
    EXPECT_EQ(read_all(out), reference(generations));
  }
  // No temporary file left behind by an interrupted write.
  for (const auto& e : fs::directory_iterator(dir_.path())) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  }
}

TEST_F(Signals, SigkillResumesFromTheLastCheckpoint) {
  const std::string out = dir_ / "net.json", cp = dir_ / "cp.json";
  const int generations = interrupt_some(SIGKILL, out, cp);
  ASSERT_GT(generations, 0);
  EXPECT_FALSE(fs::exists(out));
  resume(cp);
  EXPECT_EQ(read_all(out), reference(generations));
}

}  // namespace
}  // namespace multinav::test
