// Subspace primitives and V* (supervisor_free/subspace.h) on cases with known answers.
#include "supervisor_free/subspace.h"

#include <gtest/gtest.h>

#include "case_study_ch4.h"

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;

// span(U) == span(W) for orthonormal bases.
bool SameSubspace(const MatrixXd& U, const MatrixXd& W) {
  return U.cols() == W.cols() && SubspaceContains(U, W) && SubspaceContains(W, U);
}

MatrixXd E(int n, std::initializer_list<int> axes) {
  MatrixXd out = MatrixXd::Zero(n, static_cast<Eigen::Index>(axes.size()));
  int c = 0;
  for (int a : axes) out(a, c++) = 1.0;
  return out;
}

TEST(Subspace, ImageKernelOfARankTwoMatrix) {
  MatrixXd M(3, 3);
  M << 1, 2, 3, 2, 4, 6, 0, 1, 1;  // rank 2, kernel spanned by (1, 1, -1)
  const MatrixXd im = ImageBasis(M);
  const MatrixXd ker = KernelBasis(M);
  ASSERT_EQ(im.cols(), 2);
  ASSERT_EQ(ker.cols(), 1);
  EXPECT_NEAR((M * ker).norm(), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(ker.col(0).dot(Eigen::Vector3d(1, 1, -1).normalized())), 1.0, 1e-12);
  EXPECT_TRUE(SubspaceContains(im, M));
  EXPECT_NEAR((im.transpose() * im - MatrixXd::Identity(2, 2)).norm(), 0.0, 1e-12);
}

TEST(Subspace, ScaleInvariantRank) {
  // The Sentry B is O(1e-3): its rank must not depend on that scale.
  const HinfModel m = testing::SentrySpeedHeading();
  EXPECT_EQ(ImageBasis(m.B).cols(), 2);
  EXPECT_EQ(ImageBasis(1e6 * m.B).cols(), 2);
  EXPECT_EQ(KernelBasis(m.B).cols(), 2);
}

TEST(Subspace, SumIntersectionComplement) {
  const MatrixXd xy = E(3, {0, 1}), yz = E(3, {1, 2});
  EXPECT_TRUE(SameSubspace(SubspaceIntersection(xy, yz), E(3, {1})));
  EXPECT_EQ(SubspaceSum(xy, yz).cols(), 3);
  EXPECT_EQ(SubspaceIntersection(E(3, {0}), E(3, {2})).cols(), 0);
  EXPECT_TRUE(SameSubspace(OrthogonalComplement(xy), E(3, {2})));
  EXPECT_EQ(OrthogonalComplement(MatrixXd::Zero(3, 0)).cols(), 3);
  EXPECT_FALSE(SubspaceContains(xy, E(3, {2})));
}

TEST(Subspace, PreimageOfASingularMap) {
  MatrixXd A = MatrixXd::Zero(3, 3);  // x1' = x2, x2' = x3: A e2 = e1, A e3 = e2, A e1 = 0
  A(0, 1) = 1;
  A(1, 2) = 1;
  // A^-1(span e1) = {x : (x2, x3, 0) in span e1} = span(e1, e2); A^-1({0}) = Ker A = span e1.
  EXPECT_TRUE(SameSubspace(Preimage(A, E(3, {0})), E(3, {0, 1})));
  EXPECT_TRUE(SameSubspace(Preimage(A, MatrixXd::Zero(3, 0)), E(3, {0})));
  EXPECT_EQ(Preimage(A, MatrixXd::Identity(3, 3)).cols(), 3);
}

TEST(Subspace, VStarOfAChainOfIntegratorsIsZero) {
  // x1' = x2, x2' = x3, x3' = u, y = x1: relative degree 3 = n, nothing can hide from the output.
  MatrixXd A = MatrixXd::Zero(3, 3);
  A(0, 1) = A(1, 2) = 1;
  const MatrixXd B = E(3, {2});
  const MatrixXd C = E(3, {0}).transpose();
  const auto v = MaximalControlledInvariant(A, B, C);
  EXPECT_EQ(v.dimension(), 0);
  EXPECT_EQ(v.dimensions, (std::vector<int>{2, 1, 0}));
}

TEST(Subspace, VStarWithRelativeDegreeOne) {
  // Same chain, y = x3 (the input acts on the output directly): V* = Ker C = span(e1, e2).
  MatrixXd A = MatrixXd::Zero(3, 3);
  A(0, 1) = A(1, 2) = 1;
  const auto v = MaximalControlledInvariant(A, E(3, {2}), E(3, {2}).transpose());
  EXPECT_TRUE(SameSubspace(v.basis, E(3, {0, 1})));
  EXPECT_EQ(v.dimensions, (std::vector<int>{2}));
}

TEST(Subspace, VStarWithoutInputIsTheUnobservableSubspace) {
  const MatrixXd A = Eigen::Vector3d(1, 2, 3).asDiagonal();
  const auto v = MaximalControlledInvariant(A, MatrixXd::Zero(3, 0), E(3, {0}).transpose());
  EXPECT_TRUE(SameSubspace(v.basis, E(3, {1, 2})));
  // A coupling x2 -> x1 makes x2 observable: V* shrinks to span e3.
  MatrixXd A2 = A;
  A2(0, 1) = 1.0;
  EXPECT_TRUE(SameSubspace(MaximalControlledInvariant(A2, MatrixXd::Zero(3, 0), E(3, {0}).transpose()).basis,
                           E(3, {2})));
}

TEST(Subspace, VStarOfTheSentryModelIsTheHeadingSubspace) {
  // Surge is decoupled (A(0, 1:3) = 0), so Ker C = {u = 0} is already controlled invariant.
  const HinfModel m = testing::SentrySpeedHeading();
  const auto v = MaximalControlledInvariant(m.A, m.B, m.C);
  EXPECT_TRUE(SameSubspace(v.basis, E(4, {1, 2, 3})));
  EXPECT_TRUE(IsControlledInvariant(m.A, m.B, v.basis));
  EXPECT_NEAR((m.C * v.basis).norm(), 0.0, 1e-14);
  // With a sway-to-surge coupling and only a pure yaw torque, sway and then yaw rate become visible
  // in the surge: V_0 = {u = 0}, V_1 = {u = v = 0}, V_2 = V* = span(psi).
  HinfModel c = m;
  c.A(0, 1) = 0.3;
  const auto vc = MaximalControlledInvariant(c.A, E(4, {2}), c.C);
  EXPECT_EQ(vc.dimensions, (std::vector<int>{3, 2, 1}));
  EXPECT_TRUE(SameSubspace(vc.basis, E(4, {3})));
  EXPECT_TRUE(IsControlledInvariant(c.A, E(4, {2}), vc.basis));
  EXPECT_FALSE(IsControlledInvariant(c.A, E(4, {2}), E(4, {2, 3})));
}

}  // namespace
}  // namespace fdir::supervisor_free
