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

// Enough generations that the training is still running when the first checkpoint appears and
// the signal is sent (a generation takes milliseconds); if it finishes first anyway, the test
// says so instead of passing on nothing.
std::vector<std::string> train_args(const std::string& out) {
  return {kExe,     "train", "--scenes",      "2",   "--robots",  "6", "--population", "10",
          "--seed", "11",    "--generations", "600", "--threads", "1", "--quiet",      "--out",
          out};
}

class Signals : public ::testing::Test {
 protected:
  void SetUp() override {
    const ProcessResult r = run_process(train_args(dir_ / "reference.json"), dir_.path());
    ASSERT_EQ(r.status, 0) << r.err;
    reference_ = read_all(dir_ / "reference.json");
    ASSERT_FALSE(reference_.empty());
  }

  /// Starts a training with a checkpoint, waits for its first checkpoint, sends `sig`, and
  /// returns the exit status.
  int interrupt(int sig, const std::string& out, const std::string& checkpoint) {
    std::vector<std::string> args = train_args(out);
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
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ::kill(pid, sig);
    return wait_status(pid);
  }

  std::string resume(const std::string& checkpoint) {
    const ProcessResult r =
        run_process({kExe, "train", "--resume", checkpoint, "--quiet"}, dir_.path());
    EXPECT_EQ(r.status, 0) << r.err;
    return r.err;
  }

  ProcessTempDir dir_;
  std::string reference_;
};

TEST_F(Signals, SigtermFinishesTheGenerationAndResumesToTheSameNetwork) {
  for (int sig : {SIGTERM, SIGINT}) {
    SCOPED_TRACE("signal " + std::to_string(sig));
    const std::string out = dir_ / "net.json", cp = dir_ / "cp.json";
    fs::remove(out);
    fs::remove(cp);
    const int status = interrupt(sig, out, cp);
    ASSERT_NE(status, 0) << "training finished before the signal arrived; nothing was tested";
    EXPECT_EQ(status, 128 + sig);
    EXPECT_NE(read_all(dir_ / "stderr.txt").find("resume with: multinav train --resume"),
              std::string::npos)
        << read_all(dir_ / "stderr.txt");
    EXPECT_FALSE(fs::exists(out)) << "an interrupted training must not write its final network";
    resume(cp);
    EXPECT_EQ(read_all(out), reference_);
  }
  // No temporary file left behind by an interrupted write.
  for (const auto& e : fs::directory_iterator(dir_.path())) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  }
}

TEST_F(Signals, SigkillResumesFromTheLastCheckpoint) {
  const std::string out = dir_ / "net.json", cp = dir_ / "cp.json";
  const int status = interrupt(SIGKILL, out, cp);
  ASSERT_EQ(status, 128 + SIGKILL) << "training finished before the signal arrived";
  EXPECT_FALSE(fs::exists(out));
  resume(cp);
  EXPECT_EQ(read_all(out), reference_);
}

}  // namespace
}  // namespace multinav::test
