#include "control/intention_law_options.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "systems/framework/framework_error.h"

namespace forcesync::control {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kDt = 1e-3;
constexpr double kGamma = 0.01;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Sample {
  double f, x, xdot;
};

// Samples with every sign combination of x f and ẋ f, and zeros (sgn(0) = 0).
const Sample kSamples[] = {{-2.5, 0.21, -0.3}, {1.7, 0.2, 0.15}, {-0.3, -0.1, 0.4},
                           {0.0, 0.2, 0.1},    {0.8, 0.0, 0.0},  {-1e-3, 0.25, -2e-3}};

// The default options are the paper's law (18): the same bits as the three-argument step.
TEST(IntentionLawOptionsTest, DefaultsStepExactlyLikeThePaperLaw) {
  const IntentionLawOptions paper;
  EXPECT_TRUE(paper.IsPaper());
  const double initial[3] = {0.0, 0.0, 0.0};
  for (const Sample& s : kSamples) {
    double a[3] = {0.013, -0.021, 0.004}, b[3] = {0.013, -0.021, 0.004};
    StepAuxiliaryEstimates(kDt * kGamma, s.f, s.x, s.xdot, a);
    StepAuxiliaryEstimates(kDt, kGamma, s.f, s.x, s.xdot, paper, initial, b);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(a[i], b[i]) << "component " << i << ", f = " << s.f;
  }
}

// (18) as printed: dĉ_h/dt = −γ ẋ f; the corrected law +γ ẋ f (the gradient of (17)). Only the ĉ_h
// component changes.
TEST(IntentionLawOptionsTest, CorrectedCHatLawFlipsOnlyTheCHatStep) {
  IntentionLawOptions corrected;
  corrected.c_h_law = CHatLaw::kCorrected;
  EXPECT_FALSE(corrected.IsPaper());
  const double initial[3] = {0.0, 0.0, 0.0};
  const Sample s{-2.0, 0.22, 0.05};
  double paper[3] = {0.0, 0.0, 0.0}, fixed[3] = {0.0, 0.0, 0.0};
  StepAuxiliaryEstimates(kDt, kGamma, s.f, s.x, s.xdot, IntentionLawOptions{}, initial, paper);
  StepAuxiliaryEstimates(kDt, kGamma, s.f, s.x, s.xdot, corrected, initial, fixed);
  const double g = kDt * kGamma;
  EXPECT_DOUBLE_EQ(paper[0], -g * s.xdot * s.f);  // = +1e-6: grows while f < 0 and ẋ > 0
  EXPECT_DOUBLE_EQ(fixed[0], +g * s.xdot * s.f);
  EXPECT_EQ(paper[1], fixed[1]);
  EXPECT_EQ(paper[2], fixed[2]);
}

// The per-tick reading of γ steps by γ where the continuous reading steps by dt γ: the same step as
// the continuous reading at the gain γ/dt, up to the rounding of γ/dt · dt. It is a reading, not a
// robust variant: the options stay the paper's laws.
TEST(IntentionLawOptionsTest, PerTickReadingStepsByGammaAsTheContinuousGainGammaOverDt) {
  IntentionLawOptions tick;
  tick.gamma_reading = GammaReading::kPerTick;
  EXPECT_TRUE(tick.IsPaper());
  EXPECT_EQ(tick.RateStep(kDt), 1.0);
  EXPECT_EQ(IntentionLawOptions{}.RateStep(kDt), kDt);
  EXPECT_DOUBLE_EQ(tick.ContinuousGain(0.06, kDt), 60.0);
  EXPECT_EQ(IntentionLawOptions{}.ContinuousGain(0.06, kDt), 0.06);
  EXPECT_EQ(GammaReadingName(GammaReading::kPerTick), "per-tick");
  EXPECT_EQ(GammaReadingName(GammaReading::kContinuous), "continuous");
  const double initial[3] = {0.0, 0.0, 0.0};
  for (const Sample& s : kSamples) {
    double per_tick[3] = {0.013, -0.021, 0.004}, continuous[3] = {0.013, -0.021, 0.004};
    StepAuxiliaryEstimates(kDt, kGamma, s.f, s.x, s.xdot, tick, initial, per_tick);
    StepAuxiliaryEstimates(kDt, kGamma / kDt, s.f, s.x, s.xdot, IntentionLawOptions{}, initial,
                           continuous);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(per_tick[i], continuous[i], 1e-15) << i;
    double one[3] = {0.0, 0.0, 0.0};  // and the step itself is γ times the regressor
    StepAuxiliaryEstimates(kDt, kGamma, s.f, s.x, s.xdot, tick, initial, one);
    EXPECT_DOUBLE_EQ(one[0], -kGamma * s.xdot * s.f);
  }
}

// Boundary layer φ: the k̂ laws use |x| sat(f/φ) f, which is the paper's sgn(x f) x f once |f| ≥ φ
// and shrinks to 0 linearly (times f) inside the layer.
TEST(IntentionLawOptionsTest, BoundaryLayerSaturatesTheSignOfF) {
  IntentionLawOptions layer;
  layer.boundary_layer = 0.5;
  const double initial[3] = {0.0, 0.0, 0.0};
  const double g = kDt * kGamma;
  // Outside the layer: identical to sgn (up to rounding of |x| vs sgn(x f) x).
  double out_paper[3] = {0, 0, 0}, out_layer[3] = {0, 0, 0};
  StepAuxiliaryEstimates(kDt, kGamma, -2.0, 0.2, -0.1, IntentionLawOptions{}, initial, out_paper);
  StepAuxiliaryEstimates(kDt, kGamma, -2.0, 0.2, -0.1, layer, initial, out_layer);
  EXPECT_DOUBLE_EQ(out_layer[1], out_paper[1]);
  EXPECT_DOUBLE_EQ(out_layer[2], out_paper[2]);
  // Inside: f = 0.1 N = φ/5, x = 0.2, ẋ = −0.1 → k̂1 step −g · 0.2 · 0.2 · 0.1.
  double in[3] = {0, 0, 0};
  StepAuxiliaryEstimates(kDt, kGamma, 0.1, 0.2, -0.1, layer, initial, in);
  EXPECT_DOUBLE_EQ(in[1], -g * 0.2 * 0.2 * 0.1);
  EXPECT_DOUBLE_EQ(in[2], -g * 0.1 * 0.2 * 0.1);
  EXPECT_DOUBLE_EQ(SmoothSign(0.1, 0.5), 0.2);
  EXPECT_DOUBLE_EQ(SmoothSign(-3.0, 0.5), -1.0);
  EXPECT_EQ(SmoothSign(0.0, 0.0), 0.0);
  EXPECT_EQ(SmoothSign(-1e-300, 0.0), -1.0);
}

// The robust term x_δ of (16): sgn form for φ = 0 (bit for bit the printed expression), and with a
// boundary layer continuous in f across 0 (what stops the chattering of the learning case).
TEST(IntentionLawOptionsTest, RobustTermIsContinuousInFWithABoundaryLayer) {
  const IntentionEstimate e{0.2, 0.01, -0.04, -0.002};
  for (const Sample& s : kSamples)
    EXPECT_EQ(RobustTerm(e, s.f, s.x, s.xdot, 0.0),
              e.k1_hat * Sgn(s.x * s.f) * s.x + e.k2_hat * Sgn(s.xdot * s.f) * s.xdot);
  // φ = 0: a jump of 2 |k̂1| x when f changes sign; φ = 0.2 N: a change of O(Δf).
  const double jump = RobustTerm(e, 1e-9, 0.2, 0.0, 0.0) - RobustTerm(e, -1e-9, 0.2, 0.0, 0.0);
  EXPECT_NEAR(std::abs(jump), 2 * 0.04 * 0.2, 1e-15);
  const double smooth = RobustTerm(e, 1e-9, 0.2, 0.0, 0.2) - RobustTerm(e, -1e-9, 0.2, 0.0, 0.2);
  EXPECT_LT(std::abs(smooth), 1e-9);
}

// Dead zone d: no adaptation while |f| ≤ d, then on f − d sgn(f) (continuous).
TEST(IntentionLawOptionsTest, DeadZoneFreezesSmallForces) {
  EXPECT_EQ(DeadZone(0.05, 0.1), 0.0);
  EXPECT_EQ(DeadZone(-0.1, 0.1), 0.0);
  EXPECT_DOUBLE_EQ(DeadZone(0.3, 0.1), 0.2);
  EXPECT_DOUBLE_EQ(DeadZone(-0.3, 0.1), -0.2);
  EXPECT_EQ(DeadZone(-0.3, 0.0), -0.3);
  IntentionLawOptions zone;
  zone.dead_zone = 0.1;
  const double initial[3] = {0.0, 0.0, 0.0};
  double e[3] = {0.01, -0.02, 0.003};
  StepAuxiliaryEstimates(kDt, kGamma, 0.08, 0.2, 0.1, zone, initial, e);
  EXPECT_EQ(e[0], 0.01);
  EXPECT_EQ(e[1], -0.02);
  EXPECT_EQ(e[2], 0.003);
  StepAuxiliaryEstimates(kDt, kGamma, -0.6, 0.2, 0.1, zone, initial, e);
  EXPECT_DOUBLE_EQ(e[1], -0.02 - kDt * kGamma * 0.2 * 0.5);  // |x f_a| with f_a = −0.5
}

// σ-modification: with no force the estimates leak towards their initial values at rate σ (a
// forward-Euler step of dθ̂/dt = −σ (θ̂ − θ̂(0))).
TEST(IntentionLawOptionsTest, SigmaLeaksTowardsTheInitialEstimate) {
  IntentionLawOptions leak;
  leak.sigma = 2.0;
  const double initial[3] = {0.02, 0.0, -0.01};
  double e[3] = {0.03, -0.05, -0.01};
  StepAuxiliaryEstimates(kDt, kGamma, 0.0, 0.2, 0.1, leak, initial, e);
  EXPECT_DOUBLE_EQ(e[0], 0.03 - 2.0 * kDt * (0.03 - 0.02));
  EXPECT_DOUBLE_EQ(e[1], -0.05 - 2.0 * kDt * (-0.05));
  EXPECT_EQ(e[2], -0.01);
}

// Projection onto |·| ≤ max after the step; +inf leaves the value alone.
TEST(IntentionLawOptionsTest, ProjectionClampsEachEstimateToItsBox) {
  IntentionLawOptions box;
  box.c_h_hat_max = 0.05;
  box.k1_hat_max = 0.01;
  const double initial[3] = {0.0, 0.0, 0.0};
  double e[3] = {0.2, -0.5, 7.0};
  StepAuxiliaryEstimates(kDt, kGamma, 0.0, 0.2, 0.1, box, initial, e);
  EXPECT_EQ(e[0], 0.05);
  EXPECT_EQ(e[1], -0.01);
  EXPECT_EQ(e[2], 7.0);
}

TEST(IntentionLawOptionsTest, ValidateNamesTheBadOption) {
  IntentionLawOptions o;
  EXPECT_NO_THROW(o.Validate("X 'x': "));
  o.boundary_layer = -0.1;
  EXPECT_THROW(
      try { o.Validate("AdaptiveEstimator 'e': "); } catch (const systems::ParameterError& e) {
        EXPECT_THAT(e.what(), AllOf(HasSubstr("AdaptiveEstimator 'e'"), HasSubstr("boundary_layer"),
                                    HasSubstr("-0.1")));
        throw;
      },
      systems::ParameterError);
  o = {};
  o.sigma = std::nan("");
  EXPECT_THROW(o.Validate(""), systems::ParameterError);
  o = {};
  o.k2_hat_max = 0.0;
  try {
    o.Validate("");
    ADD_FAILURE() << "k2_hat_max = 0 accepted";
  } catch (const systems::ParameterError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("k2_hat_max"), HasSubstr("inf = off")));
  }
  o.k2_hat_max = kInf;
  EXPECT_NO_THROW(o.Validate(""));
}

TEST(IntentionLawOptionsTest, CHatLawNamesRoundTrip) {
  EXPECT_EQ(ParseCHatLaw("k", CHatLawName(CHatLaw::kPaper)), CHatLaw::kPaper);
  EXPECT_EQ(ParseCHatLaw("k", CHatLawName(CHatLaw::kCorrected)), CHatLaw::kCorrected);
  try {
    ParseCHatLaw("estimator.c_h_law", "flipped");
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("estimator.c_h_law"), HasSubstr("flipped"),
                                HasSubstr("paper, corrected")));
  }
}

}  // namespace
}  // namespace forcesync::control
