// fdi/src/exact_products.h: every function gives, bit for bit, what the Eigen expression it replaces
// in the estimator FDI's detectors gives (the detectors' statistics, and so every lockstep J, must not
// change because the products were written out). Sizes: those of the project's models (n = 4, m = 2,
// the detectors' 15 and 28 parameters), both sides of Eigen's GEMM threshold, odd sizes.
#include <cstring>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "exact_products.h"

namespace {

using namespace fdi::exact;

// Values of mixed sign and magnitude, so that a sum taken in another order rounds differently.
Eigen::MatrixXd Random(int rows, int cols, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> mant(-1.0, 1.0);
  std::uniform_int_distribution<int> expo(-12, 12);
  Eigen::MatrixXd M(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) M(i, j) = std::ldexp(mant(rng), expo(rng));
  return M;
}

bool Same(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

TEST(ExactProducts, MatrixVectorAsEigen) {
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < 200; ++trial)
    for (const auto& [rows, cols] : {std::pair{4, 4}, {4, 2}, {4, 3}, {3, 5}, {5, 1}}) {
      const Eigen::MatrixXd A = Random(rows, cols, rng);
      const Eigen::VectorXd x = Random(cols, 1, rng);
      Eigen::VectorXd y = Random(rows, 1, rng), mine = y;
      y.noalias() += A * x;
      AddAx(A.data(), rows, cols, x.data(), mine.data());
      ASSERT_TRUE(Same(y, mine)) << "y += A x, " << rows << " x " << cols;
      Eigen::VectorXd fresh(rows), mine0 = Eigen::VectorXd::Zero(rows);
      fresh.noalias() = A * x;
      AddAx(A.data(), rows, cols, x.data(), mine0.data());
      ASSERT_TRUE(Same(fresh, mine0)) << "y = A x, " << rows << " x " << cols;
    }
}

TEST(ExactProducts, TransposedMatrixVectorAsEigen) {
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < 200; ++trial)
    for (const auto& [n, cols] : {std::pair{4, 2}, {4, 15}, {4, 28}, {3, 7}, {5, 9}, {1, 3}}) {
      const Eigen::MatrixXd A = Random(n, cols, rng);
      const Eigen::MatrixXd At = A.transpose();
      const Eigen::VectorXd x = Random(n, 1, rng);
      Eigen::VectorXd y = Random(cols, 1, rng), mine = y, stored = y, E(cols), O(cols);
      y.noalias() += A.transpose() * x;
      AddAtx(A.data(), n, cols, x.data(), mine.data());
      AddAtxStored(At.data(), n, cols, x.data(), stored.data(), E.data(), O.data());
      ASSERT_TRUE(Same(y, mine)) << "y += A' x, " << n << " x " << cols;
      ASSERT_TRUE(Same(y, stored)) << "y += A' x (A' stored), " << n << " x " << cols;
    }
}

TEST(ExactProducts, MatrixMatrixAsEigen) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 200; ++trial)
    for (const auto& [rows, depth, cols] : {std::tuple{4, 4, 2}, {3, 3, 2}, {5, 5, 1}, {20, 4, 2}}) {
      const Eigen::MatrixXd A = Random(rows, depth, rng), B = Random(depth, cols, rng);
      Eigen::MatrixXd C(rows, cols), mine(rows, cols);
      C.noalias() = A * B;
      SetAB(A.data(), rows, depth, B.data(), cols, mine.data());
      ASSERT_TRUE(Same(C, mine)) << "C = A B, " << rows << " x " << depth << " x " << cols;
    }
}

TEST(ExactProducts, TransposedMatrixMatrixAsEigen) {
  std::mt19937_64 rng(4);
  // Below Eigen's GEMM threshold (depth + rows + cols < 20: a vectorized reduction per coefficient) and above.
  for (int trial = 0; trial < 200; ++trial)
    for (const auto& [depth, rows, cols] : {std::tuple{4, 2, 2}, {4, 28, 2}, {4, 15, 2}, {3, 4, 2}, {5, 3, 3}, {6, 12, 1}}) {
      const Eigen::MatrixXd A = Random(depth, rows, rng), B = Random(depth, cols, rng);
      const Eigen::MatrixXd At = A.transpose();
      Eigen::MatrixXd C = Random(rows, cols, rng), mine = C, stored = C;
      Eigen::VectorXd acc(rows);
      C.noalias() += A.transpose() * B;
      AddAtB(A.data(), depth, rows, B.data(), cols, mine.data());
      AddAtBStored(At.data(), depth, rows, B.data(), cols, stored.data(), acc.data());
      ASSERT_TRUE(Same(C, mine)) << "C += A' B, " << depth << " x " << rows << " x " << cols;
      ASSERT_TRUE(Same(C, stored)) << "C += A' B (A' stored), " << depth << " x " << rows << " x " << cols;
    }
}

TEST(ExactProducts, FusedGainSampleAsEigen) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 200; ++trial)
    for (const int pf : {28, 18}) {
      const Eigen::MatrixXd SF = Random(4, pf, rng), Wsd = Random(4, 2, rng);
      const Eigen::MatrixXd SFt = SF.transpose();
      const Eigen::VectorXd e = Random(4, 1, rng);
      Eigen::VectorXd rF = Random(pf, 1, rng), rF_mine = rF;
      Eigen::MatrixXd NFD = Random(pf, 2, rng), NFD_mine = NFD;
      rF.noalias() += SF.transpose() * e;
      NFD.noalias() += SF.transpose() * Wsd;
      GainSampleFused<4, 2>(SFt.data(), pf, e.data(), Wsd.data(), rF_mine.data(), NFD_mine.data());
      ASSERT_TRUE(Same(rF, rF_mine)) << "rF, pf = " << pf;
      ASSERT_TRUE(Same(NFD, NFD_mine)) << "NFD, pf = " << pf;
    }
}

}  // namespace
