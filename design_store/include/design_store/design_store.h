// Persistent chapter-5 off-line designs (docs/design/ch5.md §2: Q1 "quad" or C1 "hull").
//
// File format: one JSON object (nlohmann-json), format "fdir-ch5-design", version 1:
//   method ("quad" | "hull"), M, follower_ids, K2 {"<id>": m x n_a}, c (N), lambda_bar, P_a, Q_a,
//   P (M matrices, hull only), lambda (q matrices M x M, hull only), certificate {lyapunov_max_eig,
//   closed_loop_max_real, tolerance, certified}, bmi_residual, bound, vc_x0, iterations, solve_ms,
//   input_hash, hash_algorithm. A matrix is {"rows": r, "cols": c, "data": [row-major]}; doubles are
//   written with 17 significant digits (exact round trip).
//
// Input hash: FNV-1a 64 (offset basis 0xcbf29ce484222325, prime 0x100000001b3) over the canonical
// text of Ch5DesignInputs (CanonicalInputText), written as 16 lower-case hex digits. The canonical
// text lists, in this order, one "key=value" line each: A, B, F, Q, Q2 (as "r c v v ..." row-major,
// every number printed with %.17g), epsilon2, c_bar, c_min, method, M, x0, every graph (name,
// leader, directed|undirected, edges as from>to sorted ascending and de-duplicated; undirected
// edges as min>max), follower ids (ascending), and the C1 parameters (gamma, start_scales, delta1,
// delta2, gain_cap_factor, lambda_box_abs, lambda_box_rel, t_max, max_halvings, bmi_margin,
// rel_tol). FNV-1a is not cryptographic: it detects stale files, not tampering.
// Load(path, expected) recomputes the hash of `expected` and refuses a file whose hash differs.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/convex_hull.h"
#include "supervisor_free/graph.h"
#include "supervisor_free/quadratic_switching.h"
#include "supervisor_free/switching.h"

namespace fdir::design_store {

/// Thrown on I/O errors, malformed files and stale (hash mismatch) files; the message names the file.
class DesignStoreError : public std::runtime_error {
 public:
  explicit DesignStoreError(const std::string& what) : std::runtime_error(what) {}
};

/// Everything the chapter-5 off-line design depends on.
struct Ch5DesignInputs {
  Eigen::MatrixXd A, B, F, Q, Q2;  ///< n x n, n x m, p x n, n x n, p x p
  double epsilon2 = 0.01;
  double c_bar = 1.0, c_min = 1e-3;
  std::string method = "quad";                     ///< "quad" (Q1) or "hull" (C1)
  int M = 1;                                       ///< 1 for quad
  Eigen::VectorXd x0;                              ///< ebar^a(t0) of the C1 objective (may be empty for quad)
  std::vector<supervisor_free::Graph> graphs;
  std::vector<std::string> graph_names;            ///< q names or empty (G1..Gq)
  supervisor_free::ConvexHullOptions hull;         ///< C1 parameters (M is taken from `M`)
};

struct StoredCh5Design {
  std::string method;
  int M = 1;
  std::vector<int> follower_ids;
  std::vector<Eigen::MatrixXd> K2;                 ///< per follower (follower_ids order), m x n_a
  Eigen::VectorXd c;                               ///< Q1 scaling (also stored for hull: its start)
  double lambda_bar = 1.0;
  Eigen::MatrixXd Pa, Qa;
  std::vector<Eigen::MatrixXd> P;                  ///< hull: M matrices
  std::vector<Eigen::MatrixXd> lambda;             ///< hull: q matrices
  supervisor_free::SwitchingCertificate certificate;
  double bmi_residual = 0.0;                       ///< hull only
  double bound = 0.0;                              ///< quad: V_q(x0) (0 if no x0); hull: x0'(P^1)^-1 x0
  double vc_x0 = 0.0;                              ///< hull: V_c(x0)
  int iterations = 0;
  double solve_ms = 0.0;
  std::string input_hash;
};

uint64_t Fnv1a64(std::string_view bytes);
std::string CanonicalInputText(const Ch5DesignInputs& inputs);
/// 16 hex digits of Fnv1a64(CanonicalInputText(inputs)).
std::string InputHash(const Ch5DesignInputs& inputs);

/// Runs the design the inputs describe (Q1, plus C1 for method "hull") and packs it.
/// @throws supervisor_free::DesignError from the design, DesignStoreError on an unknown method.
StoredCh5Design ComputeCh5Design(const Ch5DesignInputs& inputs);

/// Packs already computed designs (hull may be null for method "quad").
StoredCh5Design PackCh5Design(const Ch5DesignInputs& inputs, const supervisor_free::SwitchingTopology& topology,
                              const supervisor_free::QuadraticSwitchingDesign& quad,
                              const supervisor_free::ConvexHullDesign* hull);

/// Writes `design` to `path` (atomically: a fresh temporary file + rename). An existing `path` is
/// replaced only if it is a design file of this project (IsDesignFile): anything else, a symbolic
/// link included, is left untouched. @throws DesignStoreError.
void Save(const std::string& path, const StoredCh5Design& design);

/// True if `path` is a readable JSON object whose "format" is "fdir-ch5-design" (detected by content).
bool IsDesignFile(const std::string& path);

/// @throws DesignStoreError if something exists at `path` that is not a regular design file.
void RefuseToReplaceForeignFile(const std::string& path);

/// Reads `path` and checks its input_hash against InputHash(expected_inputs).
/// @throws DesignStoreError if the file cannot be read, is malformed, or is stale (message names the
/// file, the stored and the expected hash).
StoredCh5Design Load(const std::string& path, const Ch5DesignInputs& expected_inputs);

/// Reads without the staleness check (inspection tools).
StoredCh5Design LoadUnchecked(const std::string& path);

/// The text of a design file -> design, without the staleness check; `origin` names it in errors.
/// @throws DesignStoreError (and only that) for anything malformed.
StoredCh5Design ParseDesignText(const std::string& text, const std::string& origin);

}  // namespace fdir::design_store
