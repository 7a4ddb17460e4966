// The paper's figure claims, checked quantitatively on the scenarios that
// `spacedyn reproduce` runs (tolerances argued in docs/paper-reproduction.md).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "spacedyn/models/rrc7.hpp"
#include "teleop_commands.hpp"

namespace {

using namespace spacedyn;

// runs a scenario of paper_scenarios() once per test process
const TeleopResult& run(const std::string& name) {
  static std::map<std::string, TeleopResult> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  static const Model model(rrc7_parameters());
  for (const cli::PaperScenario& s : cli::paper_scenarios()) {
    if (s.name != name) continue;
    State initial(model);
    initial.q = s.configuration == 1 ? rrc7_q_init1() : rrc7_q_init2();
    return cache.emplace(name, run_teleop(model, s.options, initial)).first->second;
  }
  throw std::runtime_error("no scenario " + name);
}

double max_over(const TeleopResult& r, double (*f)(const TeleopSample&), double t_from = 0.0) {
  double m = 0.0;
  for (const TeleopSample& s : r.samples)
    if (s.t >= t_from) m = std::max(m, f(s));
  return m;
}
double speed(const TeleopSample& s) { return s.qd.norm(); }
double deviation(const TeleopSample& s) { return s.path_deviation; }
double orientation(const TeleopSample& s) { return s.orientation_error; }

// time of the largest |qd| after t_from, and time of the smallest c'c
double time_of_peak(const TeleopResult& r, double t_from) {
  double m = -1.0, t = 0.0;
  for (const TeleopSample& s : r.samples)
    if (s.t >= t_from && speed(s) > m) m = speed(s), t = s.t;
  return t;
}
double time_of_min_cTc(const TeleopResult& r) {
  double m = INFINITY, t = NAN;
  for (const TeleopSample& s : r.samples)
    if (s.cTc < m) m = s.cTc, t = s.t;
  return t;
}

// SC laws keep J qd = l det S exactly: the path error is integration round-off
constexpr double kPathTolerance = 1e-5;  // m, the bound (we measure ~1e-13)

TEST(PaperFigures, Fig1PseudoinverseBlowsUpAtRankLoss) {
  const TeleopResult& r = run("fig1_pinv");
  ASSERT_EQ(r.reason, StopReason::BlowUp);
  const TeleopSample& end = r.samples.back();
  // blow-up where sigma_min of J_GJ has fallen by an order of magnitude from its start
  EXPECT_LT(end.sigma_min, 0.1 * r.samples.front().sigma_min);
  // after a travel near the reconstruction's 0.36 m
  EXPECT_GT(end.travel, 0.33);
  EXPECT_LT(end.travel, 0.39);
  // until then the pseudoinverse tracks the line exactly
  EXPECT_LT(max_over(r, deviation), kPathTolerance);
}

TEST(PaperFigures, Fig2ScPseudoinverseStaysBoundedAndStops) {
  const TeleopResult& r = run("fig2_sc_pinv");
  EXPECT_EQ(r.reason, StopReason::Time);
  // bounded: never above twice the initial speed; tends to zero at the critical point
  const double v0 = speed(r.samples.front());
  EXPECT_LT(max_over(r, speed), 2.0 * v0);
  EXPECT_LT(speed(r.samples.back()), 0.02 * max_over(r, speed));
  EXPECT_LT(max_over(r, deviation), kPathTolerance);
  EXPECT_LT(max_over(r, orientation), kPathTolerance);
  // it approaches the singularity the pseudoinverse blew up at (same travel within 1 cm)
  EXPECT_NEAR(r.samples.back().travel, run("fig1_pinv").samples.back().travel, 0.01);
}

TEST(PaperFigures, Fig3ScNullSpaceFastStartAndLatePeakAtMinimumOfC) {
  const TeleopResult& r = run("fig3_sc_nsm_q1");
  const TeleopResult& pinv = run("fig2_sc_pinv");
  // several times faster initial reconfiguration than SC pseudoinverse
  EXPECT_GT(speed(r.samples.front()), 3.0 * speed(pinv.samples.front()));
  // a late speed peak (after the initial transient) at the minimum of c'c
  const double t_peak = time_of_peak(r, 2.0);
  EXPECT_NEAR(t_peak, time_of_min_cTc(r), 1.0);
  EXPECT_GT(max_over(r, speed, 2.0), 2.0 * speed(pinv.samples.back()));
  EXPECT_LT(max_over(r, deviation), kPathTolerance);
}

TEST(PaperFigures, Fig4ScNullSpaceNoFastStartButLatePeak) {
  const TeleopResult& r = run("fig4_sc_nsm_q2");
  const TeleopResult& pinv = run("fig5_sc_pinv_q2");
  // configuration 2 is near-optimal: no fast start (within 10 % of SC pseudoinverse)
  EXPECT_NEAR(speed(r.samples.front()), speed(pinv.samples.front()),
              0.1 * speed(pinv.samples.front()));
  // the end-of-motion peak remains, at the minimum of c'c
  EXPECT_GT(max_over(r, speed), 10.0 * speed(r.samples.front()));
  EXPECT_NEAR(time_of_peak(r, 0.0), time_of_min_cTc(r), 1.0);
}

TEST(PaperFigures, Fig5ScPseudoinverseIsSmooth) {
  const TeleopResult& r = run("fig5_sc_pinv_q2");
  EXPECT_EQ(r.reason, StopReason::Time);
  EXPECT_LT(max_over(r, speed), 2.0 * speed(r.samples.front()));
  EXPECT_LT(max_over(r, deviation), kPathTolerance);
  // joint speed changes slowly: no step between samples above 1 % of the peak
  double jump = 0.0;
  for (std::size_t i = 1; i < r.samples.size(); ++i)
    jump = std::max(jump, (r.samples[i].qd - r.samples[i - 1].qd).norm());
  EXPECT_LT(jump, 0.01 * max_over(r, speed));
}

TEST(PaperFigures, Fig6NullSpaceDisturbsTheBaseNoMoreThanScPseudoinverse) {
  const char* pairs[2][2] = {{"fig2_sc_pinv", "fig3_sc_nsm_q1"},
                             {"fig5_sc_pinv_q2", "fig4_sc_nsm_q2"}};
  for (const auto& p : pairs) {
    const TeleopResult& pinv = run(p[0]);
    const TeleopResult& nsm = run(p[1]);
    // at equal travel over the common range before the final approach to the singularity
    for (double s = 0.05; s <= 0.35 + 1e-9; s += 0.05) {
      const double a_pinv = cli::base_angle_at_travel(pinv, s);
      const double a_nsm = cli::base_angle_at_travel(nsm, s);
      ASSERT_FALSE(std::isnan(a_pinv) || std::isnan(a_nsm)) << p[0] << " travel " << s;
      EXPECT_LE(a_nsm, a_pinv) << p[1] << " vs " << p[0] << " at travel " << s;
      // the gain is modest (the paper: "not that big"): below 15 %
      EXPECT_GT(a_nsm, 0.85 * a_pinv) << p[1] << " vs " << p[0] << " at travel " << s;
    }
  }
}

TEST(PaperFigures, DampedLeastSquaresLeavesTheLineWhereScDoesNot) {
  const TeleopResult& dls = run("dls_q1");
  EXPECT_NE(dls.reason, StopReason::BlowUp);
  EXPECT_GT(max_over(dls, deviation), 0.01);  // centimetres
  EXPECT_LT(max_over(run("fig2_sc_pinv"), deviation), kPathTolerance);
}

}  // namespace
