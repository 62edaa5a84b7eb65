// The field terms of eq. 15, 16, 28, 43 and 45 against hand-computed values and finite differences.
#include "swirl/fields.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

namespace swirl {
namespace {

WeightParams profile(WeightProfile p, double delta = 1.5, double cutoff = 1.5) {
  WeightParams w;
  w.profile = p;
  w.delta = delta;
  w.cutoff = cutoff;
  return w;
}

TEST(Weight, LinearHandValues) {
  const WeightParams w = profile(WeightProfile::Linear);
  EXPECT_DOUBLE_EQ(weight(w, 2.0, 2.0), 1.0);    // at contact
  EXPECT_DOUBLE_EQ(weight(w, 2.75, 2.0), 0.5);   // halfway through the shell
  EXPECT_DOUBLE_EQ(weight(w, 3.5, 2.0), 0.0);    // the shell's outer edge
  EXPECT_DOUBLE_EQ(weight(w, 9.0, 2.0), 0.0);
}

TEST(Weight, SinusoidalHandValues) {
  const WeightParams w = profile(WeightProfile::Sinusoidal);
  EXPECT_DOUBLE_EQ(weight(w, 2.0, 2.0), 1.0);
  EXPECT_NEAR(weight(w, 2.75, 2.0), 0.5, 1e-15);
  EXPECT_NEAR(weight(w, 2.0 + 1.5 / 3.0, 2.0), 0.75, 1e-15);  // (cos(pi/3) + 1) / 2
  EXPECT_DOUBLE_EQ(weight(w, 3.5, 2.0), 0.0);
}

TEST(Weight, ExponentialReachesBetaAtDeltaAndZeroAtTheRingEdge) {
  // With a far cutoff the shift is negligible and sigma(contact + delta) = beta (eq. 45).
  WeightParams far = profile(WeightProfile::Exponential, 1.5, 60.0);
  EXPECT_DOUBLE_EQ(weight(far, 2.0, 2.0), 1.0);
  EXPECT_NEAR(weight(far, 3.5, 2.0), 0.05, 1e-12);
  const WeightParams w = profile(WeightProfile::Exponential, 1.5, 3.0);
  EXPECT_DOUBLE_EQ(weight(w, 2.0, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(weight(w, 5.0, 2.0), 0.0);
  EXPECT_NEAR(weight(w, 4.9999999, 2.0), 0.0, 1e-6);  // continuous where sensing ends
  // beta^(s/delta) shifted: s = 1.5 gives (0.05 - 0.0025) / (1 - 0.0025).
  EXPECT_NEAR(weight(w, 3.5, 2.0), (0.05 - 0.0025) / 0.9975, 1e-12);
}

TEST(Weight, EveryProfileFallsMonotonicallyThroughTheShell) {
  for (WeightProfile p : {WeightProfile::Linear, WeightProfile::Sinusoidal, WeightProfile::Exponential}) {
    const WeightParams w = profile(p);
    double last = weight(w, 2.0, 2.0);
    for (double r = 2.01; r < 3.6; r += 0.01) {
      const double v = weight(w, r, 2.0);
      EXPECT_LE(v, last) << "profile " << static_cast<int>(p) << " r " << r;
      last = v;
    }
  }
}

TEST(Weight, InsideContactBarrierGrowsAndPaperVanishes) {
  WeightParams w = profile(WeightProfile::Linear);
  EXPECT_DOUBLE_EQ(weight(w, 1.7, 2.0), 1.2);  // 1 + 0.3/1.5
  EXPECT_GT(weight(w, 1.0, 2.0), weight(w, 1.7, 2.0));
  w.contact = ContactWeight::Paper;
  EXPECT_DOUBLE_EQ(weight(w, 1.7, 2.0), 0.0);  // eq. 43's unit step: overlapping discs feel nothing
}

TEST(Crf, LinearFormHandValues) {
  CrfParams p;  // kr = 2, kt = 1, axis +z
  const CrfTerms t = conflictField(p, Vec3(-3, 0, 0), 0.5);
  EXPECT_TRUE(t.radial.isApprox(Vec3(-3, 0, 0)));          // 0.5 * 2 * (-3, 0)
  EXPECT_TRUE(t.tangential.isApprox(Vec3(0, -1.5, 0)));    // 0.5 * 1 * R(-3, 0) = 0.5 * (0, -3)
}

TEST(Crf, UnitFormHasTheGainsAsMagnitudes) {
  CrfParams p;
  p.form = CrfForm::Unit;
  const CrfTerms t = conflictField(p, Vec3(1.2, -2.5, 0), 0.3);
  EXPECT_NEAR(t.radial.norm(), 0.3 * 2.0, 1e-12);
  EXPECT_NEAR(t.tangential.norm(), 0.3 * 1.0, 1e-12);
}

TEST(Crf, RadialAndTangentialAreOrthogonal) {  // eq. 17
  for (CrfForm form : {CrfForm::Linear, CrfForm::Unit}) {
    CrfParams p;
    p.form = form;
    p.axis = Vec3(0.3, -0.2, 1.0).normalized();
    for (const Vec3& d : {Vec3(1, 2, 3), Vec3(-2, 0.5, 0), Vec3(0.1, -3, 1)}) {
      const CrfTerms t = conflictField(p, d, 0.7);
      EXPECT_NEAR(t.radial.dot(t.tangential), 0.0, 1e-12);
    }
  }
}

TEST(Crf, TwoDCirculationIsPlusNinetyDegrees) {
  EXPECT_TRUE(circulate(Vec3::UnitZ(), Vec3(1, 0, 0)).isApprox(Vec3(0, 1, 0)));
  EXPECT_TRUE(circulate(Vec3::UnitZ(), Vec3(0, 1, 0)).isApprox(Vec3(-1, 0, 0)));
}

TEST(Crf, TangentialVanishesAlongTheAxisIn3D) {
  CrfParams p;
  p.form = CrfForm::Unit;
  const CrfTerms t = conflictField(p, Vec3(0, 0, 2.5), 1.0);
  EXPECT_EQ(t.tangential, Vec3::Zero());
  EXPECT_TRUE(t.radial.isApprox(Vec3(0, 0, 2.0)));
}

// The CRF of one neighbour as a field of d = x_i - x_j, with the linear weight.
Vec3 radialAt(const Vec3& d) {
  return conflictField(CrfParams{}, d, weight(profile(WeightProfile::Linear), d.norm(), 2.0)).radial;
}
Vec3 tangentialAt(const Vec3& d) {
  return conflictField(CrfParams{}, d, weight(profile(WeightProfile::Linear), d.norm(), 2.0)).tangential;
}

TEST(Crf, RadialPartIsTheGradientOfItsPotential) {
  // eq. 15: ucr = grad Vr. With the linear form, Vr(r) = -int_r^inf kr sigma(s) s ds; check grad by differences.
  const auto potential = [](double r) {
    const int n = 20000;
    const double a = r, b = 3.5;  // sigma is 0 beyond 3.5
    if (a >= b) return 0.0;
    double sum = 0.0;
    const double h = (b - a) / n;
    for (int k = 0; k <= n; ++k) {  // Simpson
      const double s = a + k * h;
      const double f = 2.0 * weight(profile(WeightProfile::Linear), s, 2.0) * s;
      sum += f * (k == 0 || k == n ? 1.0 : (k % 2 ? 4.0 : 2.0));
    }
    return -sum * h / 3.0;
  };
  const double h = 1e-5;
  for (const Vec3& d : {Vec3(2.3, 0.4, 0), Vec3(-1.5, 1.9, 0), Vec3(0.2, -2.9, 0)}) {
    const Vec3 field = radialAt(d);
    for (int axis = 0; axis < 2; ++axis) {
      const Vec3 e = Vec3::Unit(axis) * h;
      const double grad = (potential((d + e).norm()) - potential((d - e).norm())) / (2 * h);
      EXPECT_NEAR(field[axis], grad, 1e-6) << d.transpose();
    }
  }
}

TEST(Crf, RadialPartIsCurlFreeAndTangentialPartDivergenceFree) {
  // eq. 15 (a gradient) and eq. 16 (a curl, so divergence-free), by central differences in the shell.
  const double h = 1e-6;
  for (const Vec3& d : {Vec3(2.3, 0.4, 0), Vec3(-1.5, 1.9, 0), Vec3(0.2, -2.9, 0), Vec3(-2.6, -0.7, 0)}) {
    const Vec3 ex = Vec3::UnitX() * h, ey = Vec3::UnitY() * h;
    const double curl = (radialAt(d + ex).y() - radialAt(d - ex).y()) / (2 * h) -
                        (radialAt(d + ey).x() - radialAt(d - ey).x()) / (2 * h);
    const double div = (tangentialAt(d + ex).x() - tangentialAt(d - ex).x()) / (2 * h) +
                       (tangentialAt(d + ey).y() - tangentialAt(d - ey).y()) / (2 * h);
    EXPECT_NEAR(curl, 0.0, 1e-6) << d.transpose();
    EXPECT_NEAR(div, 0.0, 1e-6) << d.transpose();
  }
}

TEST(Purpose, AttractorIsMinusTheGradientOfItsQuadraticPotential) {
  PurposeParams p;
  p.max_speed = std::numeric_limits<double>::infinity();
  const Vec3 goal(4, -1, 0);
  const auto V = [&](const Vec3& x) { return 0.5 * p.kg * (x - goal).squaredNorm(); };
  const Vec3 x(-2, 3, 0);
  const Vec3 ug = purposeField(p, x, goal);
  const double h = 1e-6;
  for (int axis = 0; axis < 3; ++axis) {
    const Vec3 e = Vec3::Unit(axis) * h;
    EXPECT_NEAR(ug[axis], -(V(x + e) - V(x - e)) / (2 * h), 1e-6);
  }
  EXPECT_TRUE(ug.isApprox(0.4 * (goal - x)));
}

TEST(Purpose, SaturatedAttractorKeepsItsDirection) {
  PurposeParams p;  // max_speed 1
  const Vec3 ug = purposeField(p, Vec3(-10, 0, 0), Vec3(10, 0, 0));
  EXPECT_TRUE(ug.isApprox(Vec3(1, 0, 0)));
  const Vec3 near = purposeField(p, Vec3(1, 0, 0), Vec3(2, 0, 0));
  EXPECT_TRUE(near.isApprox(Vec3(0.4, 0, 0)));  // below the cap: Kg (C - x)
}

TEST(Purpose, ConstantFieldIgnoresPositionAndGoal) {
  PurposeParams p;
  p.kind = PurposeKind::Constant;
  p.velocity = Vec3(-1, 0, 0);
  EXPECT_EQ(purposeField(p, Vec3(3, 2, 0), Vec3(9, 9, 0)), Vec3(-1, 0, 0));
}

TEST(Guard, RampsFromEpsilonAndMatchesCaseFive) {
  GuardParams g{30.0, 0.0};  // Case 5: 30 * penetration
  EXPECT_EQ(obstacleGuard(g, 0.1, Vec3(0, -1, 0)), Vec3::Zero());
  EXPECT_TRUE(obstacleGuard(g, -0.2, Vec3(0, -1, 0)).isApprox(Vec3(0, -6, 0)));
  GuardParams thin{10.0, 0.5};
  EXPECT_EQ(obstacleGuard(thin, 0.5, Vec3(1, 0, 0)), Vec3::Zero());
  EXPECT_TRUE(obstacleGuard(thin, 0.25, Vec3(1, 0, 0)).isApprox(Vec3(2.5, 0, 0)));
}

}  // namespace
}  // namespace swirl
