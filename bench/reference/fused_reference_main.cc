// fused_reference: runs the hand-fused reference loop of the paper's Section 5.1 and prints its
// metrics and the wall time of RunFused (std::chrono::steady_clock).
//
//   fused_reference --scenario point-to-point|periodic|arbitrary
//                   --controller impedance|adaptive|learning|nn
//                   [--duration D] [--dt DT] [--h H] [--repeat N]
//                   [--omega-n W] [--md MD] [--cd CD] [--gamma G] [--nn-eps E] [--nn-width W]
//                   [--nn-fscale F] [--nn-xscale X] [--nn-vscale V]
//                   [--csv FILE]
//
// --duration defaults to the paper's case (15 / 20 / 4 s). --csv writes the per-tick series.
// Exit status: 0 on success, 2 on a bad argument or configuration, 1 if the run was not finite.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "bench/reference/fused_reference.h"

namespace {

using forcesync::reference::FusedConfig;
using forcesync::reference::FusedResult;

double ParseDouble(std::string_view flag, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0') {
    throw std::invalid_argument(std::string(flag) + ": not a number: '" + text + "'");
  }
  return v;
}

void WriteCsv(const std::string& path, const FusedResult& r) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out.precision(12);
  out << "t,x,y,x_h,f,f_filt,x0,x_d,x_r,q1,q2,e1,e2,xh_hat,ch_hat,k1_hat,k2_hat,ups1,ups2,ups3,u1,"
         "u2\n";
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    out << r.t[i] << ',' << r.x[i] << ',' << r.y[i] << ',' << r.x_h[i] << ',' << r.f[i] << ','
        << r.f_filt[i] << ',' << r.x0[i] << ',' << r.x_d[i] << ',' << r.x_r[i] << ',' << r.q1[i]
        << ',' << r.q2[i] << ',' << r.e1[i] << ',' << r.e2[i] << ',' << r.xh_hat[i] << ','
        << r.ch_hat[i] << ',' << r.k1_hat[i] << ',' << r.k2_hat[i] << ',' << r.ups1[i] << ','
        << r.ups2[i] << ',' << r.ups3[i] << ',' << r.u1[i] << ',' << r.u2[i] << '\n';
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace forcesync::reference;
  FusedConfig cfg;
  int repeat = 1;
  std::string csv;
  try {
    std::string scenario = "point-to-point", controller = "adaptive";
    double duration = NAN, dt = NAN, h = NAN, omega = NAN, md = NAN, cd = NAN, gamma = NAN;
    double nn_eps = NAN, nn_width = NAN, nn_fs = NAN, nn_xs = NAN, nn_vs = NAN;
    for (int i = 1; i < argc; ++i) {
      const std::string_view a = argv[i];
      if (i + 1 >= argc) throw std::invalid_argument(std::string(a) + ": missing value");
      const char* v = argv[++i];
      if (a == "--scenario") {
        scenario = v;
      } else if (a == "--controller") {
        controller = v;
      } else if (a == "--duration") {
        duration = ParseDouble(a, v);
      } else if (a == "--dt") {
        dt = ParseDouble(a, v);
      } else if (a == "--h") {
        h = ParseDouble(a, v);
      } else if (a == "--repeat") {
        repeat = static_cast<int>(ParseDouble(a, v));
        if (repeat < 1) throw std::invalid_argument("--repeat: must be >= 1");
      } else if (a == "--omega-n") {
        omega = ParseDouble(a, v);
      } else if (a == "--md") {
        md = ParseDouble(a, v);
      } else if (a == "--cd") {
        cd = ParseDouble(a, v);
      } else if (a == "--gamma") {
        gamma = ParseDouble(a, v);
      } else if (a == "--nn-eps") {
        nn_eps = ParseDouble(a, v);
      } else if (a == "--nn-width") {
        nn_width = ParseDouble(a, v);
      } else if (a == "--nn-fscale") {
        nn_fs = ParseDouble(a, v);
      } else if (a == "--nn-xscale") {
        nn_xs = ParseDouble(a, v);
      } else if (a == "--nn-vscale") {
        nn_vs = ParseDouble(a, v);
      } else if (a == "--csv") {
        csv = v;
      } else {
        throw std::invalid_argument("unknown option " + std::string(a));
      }
    }
    cfg = PaperCase(ParseScenario(scenario), ParseController(controller));
    if (!std::isnan(duration)) cfg.duration = duration;
    if (!std::isnan(dt)) cfg.dt = dt;
    if (!std::isnan(h)) cfg.h = h;
    if (!std::isnan(omega)) cfg.shaper_omega = omega;
    if (!std::isnan(md)) cfg.m_d = md;
    if (!std::isnan(cd)) cfg.c_d = cd;
    if (!std::isnan(gamma)) cfg.gamma = gamma;
    if (!std::isnan(nn_eps)) cfg.nn.epsilon = nn_eps;
    if (!std::isnan(nn_width)) cfg.nn.width = nn_width;
    if (!std::isnan(nn_fs)) cfg.nn.f_scale = nn_fs;
    if (!std::isnan(nn_xs)) cfg.nn.x_scale = nn_xs;
    if (!std::isnan(nn_vs)) cfg.nn.v_scale = nn_vs;
    cfg.Validate();
  } catch (const std::exception& e) {
    std::cerr << "fused_reference: " << e.what() << "\n";
    return 2;
  }

  FusedResult result;
  double best = 1e300, total = 0.0;
  for (int i = 0; i < repeat; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    result = RunFused(cfg);
    const auto t1 = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(t1 - t0).count();
    best = std::min(best, s);
    total += s;
  }
  const FusedMetrics& m = result.metrics;
  std::printf(
      "scenario %s controller %s duration %g dt %g h %g omega_n %g m_d %g c_d %g gamma %g\n",
      std::string(ScenarioName(cfg.scenario)).c_str(),
      std::string(ControllerName(cfg.controller)).c_str(), cfg.duration, cfg.dt, cfg.h,
      cfg.shaper_omega, cfg.m_d, cfg.c_d, cfg.gamma);
  std::printf("finite %d\n", m.finite ? 1 : 0);
  std::printf("f0 %.6f\nf_end %.6g\nrms_f %.6f\npeak_f %.6f\n", m.f0, m.f_end, m.rms_f, m.peak_f);
  std::printf("settle_time %.3f\nfirst_below_time %.3f\n", m.settle_time, m.first_below_time);
  std::printf("rms_per_period");
  for (double v : m.rms_per_period) std::printf(" %.4f", v);
  std::printf("\nmax_joint_error %.4g\nmax_abs_estimate %.4g\n", m.max_joint_error,
              m.max_abs_estimate);
  if (!result.t.empty()) {
    const std::size_t e = result.t.size() - 1;
    std::printf("final x %.6f xh_hat %.6f ch_hat %.6g k1_hat %.6g k2_hat %.6g ups %.5f %.5f %.5f\n",
                result.x[e], result.xh_hat[e], result.ch_hat[e], result.k1_hat[e], result.k2_hat[e],
                result.ups1[e], result.ups2[e], result.ups3[e]);
  }
  std::printf("wall_time_s best %.6f mean %.6f (repeat %d)\n", best, total / repeat, repeat);
  if (!csv.empty()) {
    try {
      WriteCsv(csv, result);
    } catch (const std::exception& e) {
      std::cerr << "fused_reference: " << e.what() << "\n";
      return 2;
    }
  }
  return m.finite ? 0 : 1;
}
