// The RMP algebra (navigation/rmp.h): the identities of resolve and pull-back, the pseudo-inverse, and
// the soft normalisation.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "leash/core/rng.h"
#include "leash/navigation/rmp.h"

namespace leash::navigation {
namespace {

template <int N>
Eigen::Matrix<double, N, N> randomSpd(Rng& rng) {
  Eigen::Matrix<double, N, N> B;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) B(i, j) = rng.uniform(-1, 1);
  return B * B.transpose() + 0.1 * Eigen::Matrix<double, N, N>::Identity();
}

template <int N>
Eigen::Matrix<double, N, 1> randomVector(Rng& rng, double scale = 5.0) {
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v(i) = rng.uniform(-scale, scale);
  return v;
}

TEST(PseudoInverse, IsTheInverseOfAFullRankMatrixAndMoorePenroseOtherwise) {
  Rng rng(1, "test/rmp/pinv");
  const Eigen::Matrix3d A = randomSpd<3>(rng);
  EXPECT_LT((pseudoInverse<3>(A) * A - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  const Eigen::Vector3d u = Eigen::Vector3d(1, 2, -1).normalized();
  const Eigen::Matrix3d rank1 = 4.0 * u * u.transpose();
  const Eigen::Matrix3d P = pseudoInverse<3>(rank1);
  EXPECT_LT((rank1 * P * rank1 - rank1).norm(), 1e-12);
  EXPECT_LT((P * rank1 * P - P).norm(), 1e-12);
  EXPECT_LT((P - 0.25 * u * u.transpose()).norm(), 1e-12);
  EXPECT_EQ(pseudoInverse<3>(Eigen::Matrix3d::Zero()), Eigen::Matrix3d::Zero());
  Eigen::Matrix<double, 1, 1> one;
  one(0, 0) = 4.0;
  EXPECT_EQ(pseudoInverse<1>(one)(0, 0), 0.25);
  one(0, 0) = 0.0;
  EXPECT_EQ(pseudoInverse<1>(one)(0, 0), 0.0);
}

TEST(Rmp, ResolvingOnePolicyReturnsIt) {
  Rng rng(2, "test/rmp/one");
  for (int trial = 0; trial < 20; ++trial) {
    Rmp<3> r;
    r.A = randomSpd<3>(rng);
    r.f = randomVector<3>(rng);
    const Rmp<3> out = resolve<3>({r});
    EXPECT_LT((out.f - r.f).norm(), 1e-10);
    EXPECT_EQ(out.A, r.A);
  }
  // A rank-1 metric keeps the acceleration along its direction and has nothing to say across it.
  Rmp<2> r;
  r.A << 2, 0, 0, 0;
  r.f << 3, 7;
  const Rmp<2> out = resolve<2>({r});
  EXPECT_NEAR(out.f.x(), 3.0, 1e-12);
  EXPECT_EQ(out.f.y(), 0.0);
}

TEST(Rmp, PullingBackThroughTheIdentityIsTheIdentity) {
  Rng rng(3, "test/rmp/identity");
  for (int trial = 0; trial < 20; ++trial) {
    Rmp<3> r;
    r.A = randomSpd<3>(rng);
    r.f = randomVector<3>(rng);
    const Rmp<3> q = pullback<3, 3>(r, Eigen::Matrix3d::Identity());
    EXPECT_LT((q.f - r.f).norm(), 1e-10);
    EXPECT_LT((q.A - r.A).norm(), 1e-14);
  }
  Rmp<2> r;
  r.A = randomSpd<2>(rng);
  r.f = randomVector<2>(rng);
  const Rmp<2> q = pullback<2, 2>(r, Eigen::Matrix2d::Identity());
  EXPECT_LT((q.f - r.f).norm(), 1e-10);
}

TEST(Rmp, OrthogonalMetricsKeepEachComponent) {
  Rng rng(4, "test/rmp/orthogonal");
  for (int trial = 0; trial < 20; ++trial) {
    const double angle = rng.uniform(-3, 3);
    const Eigen::Vector2d u(std::cos(angle), std::sin(angle)), w(-u.y(), u.x());
    Rmp<2> a, b;
    a.A = rng.uniform(0.1, 50) * u * u.transpose();
    b.A = rng.uniform(0.1, 50) * w * w.transpose();
    a.f = randomVector<2>(rng);
    b.f = randomVector<2>(rng);
    const Rmp<2> c = resolve<2>({a, b});
    EXPECT_NEAR(c.f.dot(u), a.f.dot(u), 1e-10);
    EXPECT_NEAR(c.f.dot(w), b.f.dot(w), 1e-10);
    EXPECT_LT((c.A - a.A - b.A).norm(), 1e-12);
  }
}

TEST(Rmp, EqualMetricsAverageAndAHeavierMetricWins) {
  Rmp<2> a, b;
  a.A = Eigen::Matrix2d::Identity();
  b.A = Eigen::Matrix2d::Identity();
  a.f << 2, 0;
  b.f << 0, 4;
  EXPECT_LT((resolve<2>({a, b}).f - Eigen::Vector2d(1, 2)).norm(), 1e-12);
  b.A *= 3.0;
  EXPECT_LT((resolve<2>({a, b}).f - Eigen::Vector2d(0.5, 3)).norm(), 1e-12);
  EXPECT_EQ(resolve<2>({}).f, Eigen::Vector2d::Zero());
}

TEST(Rmp, ResolveIsAssociative) {
  Rng rng(5, "test/rmp/associative");
  std::vector<Rmp<3>> rmps(3);
  for (auto& r : rmps) {
    const Eigen::Vector3d u = randomVector<3>(rng, 1.0).normalized();
    r.A = rng.uniform(0.5, 5) * u * u.transpose();  // rank 1, so partial sums are singular
    r.f = randomVector<3>(rng);
  }
  const Rmp<3> all = resolve<3>(rmps);
  const Rmp<3> nested = resolve<3>({resolve<3>({rmps[0], rmps[1]}), rmps[2]});
  EXPECT_LT((all.f - nested.f).norm(), 1e-9);
  EXPECT_LT((all.A - nested.A).norm(), 1e-12);
}

TEST(Rmp, PullBackWithCurvatureReproducesTheTaskAcceleration) {
  // With an invertible Jacobian the pulled-back acceleration qdd satisfies J qdd + Jdot qdot = f.
  Rng rng(6, "test/rmp/curvature");
  for (int trial = 0; trial < 20; ++trial) {
    Rmp<3> r;
    r.A = randomSpd<3>(rng);
    r.f = randomVector<3>(rng);
    Eigen::Matrix3d J = randomSpd<3>(rng) + Eigen::Matrix3d::Identity();
    J(0, 1) += 0.5;  // not symmetric
    const Eigen::Vector3d curvature = randomVector<3>(rng);
    const Rmp<3> q = pullback<3, 3>(r, J, curvature);
    EXPECT_LT((J * q.f + curvature - r.f).norm(), 1e-9);
    EXPECT_LT((q.A - J.transpose() * r.A * J).norm(), 1e-12);
  }
}

TEST(Rmp, PullBackOfALowerDimensionalTaskMeetsItExactly) {
  // A 2-D task (the planar position) on SE(2): x = (q_x, q_y); the pulled-back policy commands the
  // task acceleration and nothing about the yaw.
  Rmp<2> r;
  r.A = 3.0 * Eigen::Matrix2d::Identity();
  r.f << 1.5, -2.0;
  Eigen::Matrix<double, 2, 3> J;
  J << 1, 0, 0, 0, 1, 0;
  const Rmp<3> q = pullback<2, 3>(r, J);
  EXPECT_LT((q.f - Eigen::Vector3d(1.5, -2.0, 0.0)).norm(), 1e-12);
  EXPECT_EQ(q.A(2, 2), 0.0);
}

TEST(SoftNormalize, UnitFarAwayLinearNearZero) {
  const double c = 0.2;
  const Eigen::Vector2d far(30.0, 40.0);
  EXPECT_NEAR(softNormalize<2>(far, c).norm(), 1.0, 1e-9);
  EXPECT_LT(softNormalize<2>(far, c).norm(), 1.0);
  const Eigen::Vector2d tiny(1e-6, -2e-6);
  const Eigen::Vector2d linear = tiny / (c * std::log(2.0));
  EXPECT_LT((softNormalize<2>(tiny, c) - linear).norm(), 1e-4 * linear.norm());
  EXPECT_EQ(softNormalize<2>(Eigen::Vector2d::Zero(), c), Eigen::Vector2d::Zero());
  EXPECT_NEAR(softNorm(1.0, c), 1.0 + c * std::log1p(std::exp(-2.0 * c)), 1e-15);
}

}  // namespace
}  // namespace leash::navigation
