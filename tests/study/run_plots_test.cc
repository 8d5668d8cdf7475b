// The figures of one run (RunPlots, as RigDefinition::WriteRunPlots draws them) as the config key
// plots.renderer chooses who draws them: a real short run of the arm's loop, real files; gnuplot
// made unreachable through PATH.

#include "study/run_plots.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "diagrams/arm_config.h"
#include "rigs/arm_rig.h"
#include "rigs/wrist_rig.h"
#include "study/config_loader.h"
#include "study/loop_run.h"
#include "study/usage_error.h"
#include "tests/support/test_directory.h"

namespace forcesync::study {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

const rigs::ArmRig kArm;

// A short adaptive run (closed-form arm, rk4, 0.2 s) with `renderer` ("" = the default).
RunResult ShortRun(const std::string& renderer = "") {
  diagrams::ArmConfig c;
  c.SetValue("arm.backend", "closed-form");
  c.SetValue("integrator.method", "rk4");
  c.SetValue("integrator.fixed_step", "0.001");
  c.SetValue("run.duration", "0.2");
  if (!renderer.empty()) c.SetValue("plots.renderer", renderer);
  return RunLoop(kArm, c);
}

// The width and height from a PNG's IHDR chunk (after checking the signature).
std::pair<int, int> PngSize(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char head[24] = {};
  in.read(reinterpret_cast<char*>(head), 24);
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (in.gcount() != 24 || !std::equal(signature, signature + 8, head)) return {0, 0};
  auto be32 = [&](int at) {
    return static_cast<int>((head[at] << 24) | (head[at + 1] << 16) | (head[at + 2] << 8) |
                            head[at + 3]);
  };
  return {be32(16), be32(20)};
}

// PATH without gnuplot for the life of the object (the process's environment; restored).
class NoGnuplotOnPath {
 public:
  NoGnuplotOnPath() : saved_(std::getenv("PATH") ? std::getenv("PATH") : "") {
    ::setenv("PATH", "/nonexistent", 1);
  }
  ~NoGnuplotOnPath() { ::setenv("PATH", saved_.c_str(), 1); }

 private:
  std::string saved_;
};

class RunPlotsTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = scratch_.path(); }
  forcesync::test::TestDirectory scratch_{"forcesync-run-output-test"};
  fs::path dir_;
};

TEST_F(RunPlotsTest, TheBuiltInRendererDrawsEveryFigureWithoutGnuplot) {
  const RunResult r = ShortRun();
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  ASSERT_EQ(r.config->loop.plots_renderer, analysis::PlotRenderer::kBuiltin);  // the default
  std::vector<std::string> written;
  {
    NoGnuplotOnPath no_gnuplot;
    written = kArm.WriteRunPlots(r, dir_);
  }
  EXPECT_THAT(written, ElementsAre("position.png", "force.png", "estimates.png", "joint_error.png",
                                   "inner_parameters.png"));
  for (const std::string& name : written) {
    SCOPED_TRACE(name);
    const auto [width, height] = PngSize(dir_ / name);
    EXPECT_EQ(width, 1000);
    // One panel 600 px, two stacked panels 400 px each (GnuplotPlot's default sizes).
    EXPECT_EQ(height, name == "force.png" || name == "estimates.png" ? 800 : 600);
  }
}

TEST_F(RunPlotsTest, TheGnuplotRendererNeedsGnuplotAndThenWritesNothing) {
  const RunResult r = ShortRun("gnuplot");
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  {
    NoGnuplotOnPath no_gnuplot;
    try {
      kArm.WriteRunPlots(r, dir_);
      FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr("gnuplot is not installed"));
    }
  }
  EXPECT_TRUE(fs::is_empty(dir_));  // no PNG, no temporary
}

TEST_F(RunPlotsTest, PlotsRendererIsAConfigKeyCheckedWhereItIsSet) {
  ConfigRequest request;
  request.sets = {"plots.renderer=gnuplot"};
  EXPECT_EQ(ResolveConfig(kArm, request).config->loop.plots_renderer,
            analysis::PlotRenderer::kGnuplot);
  EXPECT_THAT(ResolveConfig(kArm, request).config->ChangedKeys(),
              ElementsAre("plots.renderer=gnuplot"));
  request.sets = {"plots.renderer=cairo"};
  try {
    ResolveConfig(kArm, request);
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--set plots.renderer=cairo"));
    EXPECT_THAT(e.what(), HasSubstr("allowed: builtin, gnuplot"));
  }
  ConfigRequest wrist;
  wrist.config_text = "plots:\n  renderer: gnuplot\n";
  EXPECT_EQ(ResolveConfig(rigs::WristRig(), wrist).config->loop.plots_renderer,
            analysis::PlotRenderer::kGnuplot);
}

}  // namespace
}  // namespace forcesync::study
