// Exact small products for the estimator FDI's per-sample loops (internal to fdir_fdi, not installed).
//
// The detectors (EstimatorFdi::Detect, GainDetect) run every step over hundreds of samples of
// products of tiny dynamic-size matrices (n = 4, m = 2, p ~ 30), where Eigen's dynamic-size kernels
// cost more in packing, dispatch and temporaries than in arithmetic. These functions do the same
// products on raw column-major storage, allocate nothing, and sum in exactly the order Eigen 3.4
// uses for the expression each one replaces (SSE2: lanes of two doubles, no FMA, the project's
// compiler flags), so the detectors' statistics stay bit-identical to the Eigen expressions. The
// order of every sum is the contract: tests/unit/fdi/exact_products_test.cc compares each function
// with its Eigen expression bit for bit (state dimensions below 8: Eigen's GEMM kernel splits longer
// depths over two accumulators); do not "simplify" a sum.
#pragma once

namespace fdi::exact {

// y += A x, A rows x cols: Eigen's column-major matrix-vector kernel, per row one running sum from 0.
inline void AddAx(const double* A, int rows, int cols, const double* x, double* y) {
  for (int i = 0; i < rows; ++i) {
    double acc = 0.0;
    for (int j = 0; j < cols; ++j) acc = A[i + j * rows] * x[j] + acc;
    y[i] = acc + y[i];
  }
}

// y += A' x, A n x cols: Eigen's row-major matrix-vector kernel, per column two lanes (even and odd
// rows) summed from 0, then lane 0 + lane 1, then a last odd row.
inline void AddAtx(const double* A, int n, int cols, const double* x, double* y) {
  for (int c = 0; c < cols; ++c) {
    const double* a = A + c * n;
    double e = 0.0, o = 0.0;
    int r = 0;
    for (; r + 2 <= n; r += 2) e = a[r] * x[r] + e, o = a[r + 1] * x[r + 1] + o;
    double cc = e + o;
    for (; r < n; ++r) cc += a[r] * x[r];
    y[c] += cc;
  }
}

// The same sum as AddAtx with A' stored (At: cols x n, column-major, At[c + r * cols] = A(r, c)),
// every column's two lanes kept in E, O (cols each): the loops run over c innermost and vectorize
// without reordering any sum.
inline void AddAtxStored(const double* __restrict At, int n, int cols, const double* __restrict x, double* __restrict y,
                         double* __restrict E, double* __restrict O) {
  for (int c = 0; c < cols; ++c) E[c] = 0.0, O[c] = 0.0;
  int r = 0;
  for (; r + 2 <= n; r += 2) {
    const double xe = x[r], xo = x[r + 1];
    const double* __restrict ae = At + r * cols;
    const double* __restrict ao = At + (r + 1) * cols;
    for (int c = 0; c < cols; ++c) E[c] = ae[c] * xe + E[c], O[c] = ao[c] * xo + O[c];
  }
  for (int c = 0; c < cols; ++c) {
    double cc = E[c] + O[c];
    for (int rr = r; rr < n; ++rr) cc += At[c + rr * cols] * x[rr];
    y[c] += cc;
  }
}

// Eigen's vectorized sum reduction of a[i] * b[i] (i < n) on a dynamic-size expression: two
// accumulators of two lanes each, combined, a last pair, then lane 0 + lane 1, then a last element.
inline double ReduxDot(const double* a, const double* b, int n) {
  if (n < 2) return n ? a[0] * b[0] : 0.0;
  const int size1 = n / 2 * 2, size2 = n / 4 * 4;
  double r0 = a[0] * b[0], r1 = a[1] * b[1];
  if (size1 > 2) {
    double s0 = a[2] * b[2], s1 = a[3] * b[3];
    for (int i = 4; i < size2; i += 4) {
      r0 = r0 + a[i] * b[i], r1 = r1 + a[i + 1] * b[i + 1];
      s0 = s0 + a[i + 2] * b[i + 2], s1 = s1 + a[i + 3] * b[i + 3];
    }
    r0 = r0 + s0, r1 = r1 + s1;
    if (size1 > size2) r0 = r0 + a[size2] * b[size2], r1 = r1 + a[size2 + 1] * b[size2 + 1];
  }
  double res = r0 + r1;
  for (int i = size1; i < n; ++i) res = res + a[i] * b[i];
  return res;
}

// C = A B, A rows x depth, B depth x cols (column-major, C not aliased). Eigen evaluates it
// coefficient-wise below its GEMM threshold (depth + rows + cols < 20): per coefficient a running
// sum from the first product; above, GEMM: a running sum from 0 (the same but for the sign of a zero).
inline void SetAB(const double* A, int rows, int depth, const double* B, int cols, double* C) {
  const bool gemm = depth + rows + cols >= 20;
  for (int c = 0; c < cols; ++c)
    for (int i = 0; i < rows; ++i) {
      double acc = gemm ? A[i] * B[c * depth] + 0.0 : A[i] * B[c * depth];
      for (int k = 1; k < depth; ++k) acc = A[i + k * rows] * B[k + c * depth] + acc;
      C[i + c * rows] = acc;
    }
}

// C += A' B, A depth x rows, B depth x cols: below Eigen's GEMM threshold (depth + rows + cols < 20)
// each coefficient is a vectorized reduction (ReduxDot) of a column of A with a column of B; above,
// GEMM: a running sum from 0 over the depth, then added.
inline void AddAtB(const double* A, int depth, int rows, const double* B, int cols, double* C) {
  const bool gemm = depth + rows + cols >= 20;
  for (int c = 0; c < cols; ++c)
    for (int i = 0; i < rows; ++i) {
      const double* a = A + i * depth;
      const double* b = B + c * depth;
      double v;
      if (gemm) {
        v = 0.0;
        for (int k = 0; k < depth; ++k) v = a[k] * b[k] + v;
      } else {
        v = ReduxDot(a, b, depth);
      }
      C[i + c * rows] = v + C[i + c * rows];
    }
}

// AddAtB with A' stored (At: rows x depth, column-major, At[i + k * rows] = A(k, i)); in the GEMM
// case the loops run over i innermost (acc: rows) and vectorize without reordering any sum.
inline void AddAtBStored(const double* __restrict At, int depth, int rows, const double* __restrict B, int cols,
                         double* __restrict C, double* __restrict acc) {
  if (depth + rows + cols < 20) {
    for (int c = 0; c < cols; ++c)
      for (int i = 0; i < rows; ++i) {
        double a[20];
        for (int k = 0; k < depth; ++k) a[k] = At[i + k * rows];
        C[i + c * rows] = ReduxDot(a, B + c * depth, depth) + C[i + c * rows];
      }
    return;
  }
  for (int c = 0; c < cols; ++c) {
    for (int i = 0; i < rows; ++i) acc[i] = 0.0;
    for (int k = 0; k < depth; ++k) {
      const double b = B[k + c * depth];
      const double* __restrict a = At + k * rows;
      for (int i = 0; i < rows; ++i) acc[i] = a[i] * b + acc[i];
    }
    double* __restrict Cc = C + c * rows;
    for (int i = 0; i < rows; ++i) Cc[i] = acc[i] + Cc[i];
  }
}

// One sample of GainDetect's rF += SF' e and NFD += SF' Wsd (GEMM case) at compile-time sizes n = N,
// m = M, fused: each row of SF' is loaded once and both sums stay in registers. The same sums, in
// the same order, as AddAtxStored and AddAtBStored.
template <int N, int M>
void GainSampleFused(const double* __restrict SFt, int pf, const double* __restrict e, const double* __restrict wsd,
                     double* __restrict rF, double* __restrict NFD) {
  for (int i = 0; i < pf; ++i) {
    double a[N];
    for (int k = 0; k < N; ++k) a[k] = SFt[i + k * pf];
    double E = 0.0, O = 0.0;
    int r = 0;
    for (; r + 2 <= N; r += 2) E = a[r] * e[r] + E, O = a[r + 1] * e[r + 1] + O;
    double cc = E + O;
    for (; r < N; ++r) cc += a[r] * e[r];
    rF[i] += cc;
    for (int c = 0; c < M; ++c) {
      double acc = 0.0;
      for (int k = 0; k < N; ++k) acc = a[k] * wsd[k + c * N] + acc;
      NFD[i + c * pf] = acc + NFD[i + c * pf];
    }
  }
}

}  // namespace fdi::exact
