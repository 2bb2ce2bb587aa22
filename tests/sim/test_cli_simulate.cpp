// `vgrasp simulate render`: writes a PNG of the requested camera; refuses to
// overwrite without --force; rejects bad arguments with the documented exit codes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "test_util.h"

namespace vgrasp::testing {
namespace {

TEST(SimulateRenderCli, WritesThePngOfTheRequestedCamera) {
  TempDir dir;
  const std::string out = dir / "head_right.png";
  CliResult r = RunCli("simulate render --camera head_right --out " + out + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"camera\":\"head_right\""), std::string::npos) << r.out;
  const cv::Mat img = cv::imread(out, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 768);
  EXPECT_EQ(img.rows, 576);
  EXPECT_EQ(img.channels(), 3);

  const std::string wrist = dir / "wrist.png";
  r = RunCli("simulate render --scenario valve --camera wrist_left --out " + wrist);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(cv::imread(wrist).cols, 640);
}

TEST(SimulateRenderCli, SameSeedSameBytes) {
  TempDir dir;
  ASSERT_EQ(RunCli("simulate render --camera head_left --seed 3 --out " + dir / "a.png").exit_code, 0);
  ASSERT_EQ(RunCli("simulate render --camera head_left --seed 3 --out " + dir / "b.png").exit_code, 0);
  ASSERT_EQ(RunCli("simulate render --camera head_left --seed 4 --out " + dir / "c.png").exit_code, 0);
  auto bytes = [](const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  EXPECT_EQ(bytes(dir / "a.png"), bytes(dir / "b.png"));
  EXPECT_NE(bytes(dir / "a.png"), bytes(dir / "c.png"));
}

TEST(SimulateRenderCli, Errors) {
  TempDir dir;
  const std::string out = dir / "x.png";
  ASSERT_EQ(RunCli("simulate render --camera head_left --out " + out).exit_code, 0);
  CliResult r = RunCli("simulate render --camera head_left --out " + out);
  EXPECT_EQ(r.exit_code, 9) << r.err;  // kOutputExists
  EXPECT_NE(r.err.find("refusing to overwrite"), std::string::npos) << r.err;
  EXPECT_EQ(RunCli("simulate render --camera head_left --force --out " + out).exit_code, 0);

  r = RunCli("simulate render --camera head_left --out " + dir / "x.jpg");
  EXPECT_EQ(r.exit_code, 2) << r.err;  // kUsage
  EXPECT_NE(r.err.find("--out must name a .png file"), std::string::npos) << r.err;

  r = RunCli("simulate render --camera nose --out " + dir / "y.png");
  EXPECT_EQ(r.exit_code, 2) << r.err;  // CLI11 validation

  // A scenario with a mistake: exit code 3 and the file:line of the bad key.
  const std::string bad = dir / "bad.yaml";
  {
    std::ofstream f(bad);
    f << "units: mm\nrig: rigs/chapter2007.yaml\nrobot: {}\nworld:\n  valve:\n    pose: {p_mm: [0, 0]}\n";
  }
  r = RunCli("simulate render --scenario " + bad + " --camera head_left --out " + dir / "z.png");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("bad.yaml:6"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace vgrasp::testing
