// Umbrella header of supervisor_free: the math of docs/design/ch3.md (no I/O, no DDS, no global state).
//   graph.h               Laplacian blocks, pinning, spanning trees, Rows_i
//   riccati.h             CARE (B R^-1 B' or general G), Lyapunov
//   sdp.h                 LMI / SDP / LP layer over CSDP
//   certification.h       closed-loop certificates (per eigenvalue, team, local)
//   consensus_gain.h      ARE consensus gain K = -c R^-1 B' P (docs/design/ch3.md, FLAW-1 fallback)
//   healthy_design.h      Theorem 3.1 (reduced SDP), certified, with fallback
//   faults.h              fault description and channel sets
//   reconfiguration_lmi.h LMI (a) local/Kronecker/ARE forms, LMI (b) (docs/design/ch3.md, FLAW-3)
//   stuck_compensation.h  Theorem 3.3 B-1/B-2, stuck steady-state error
//   reconfiguration.h     per-mode design, certification, ReconfigureAgent (on-line entry point)
// Chapter 5 (docs/design/ch5.md, switching directed topologies):
//   switching.h           set of graphs, lambda_bar, augmented model A^a, B^a, virtual loop
//   quadratic_switching.h H1 (K_1^h), Q1 (Lemma 5.3, common quadratic Lyapunov function)
//   convex_hull.h         C1 (Algorithm 5.1, convex-hull Lyapunov function), V_c
//   local_redesign.h      R1 (on-line local redesign from the FDI report)
//   switching_bounds.h    cost bounds of docs/design/ch5.md §4
// Chapter 4 (docs/design/ch4.md, H-infinity consensus through virtual auxiliary systems):
//   subspace.h            image, kernel, sum, intersection, preimage, V* (geometric approach)
//   hinf_consensus.h      healthy design H1-H8, auxiliary law, sampled-data check
//   hinf_reconfiguration.h  on-line reconfiguration R1-R10 (V*, K1r, K2r, u^C, regularised LMI)
//   hinf_analysis.h       Cases I-V and the Gamma-hat sweep
// Chapter 6 (docs/design/ch6.md, heterogeneous output regulation):
//   output_regulation.h   regulator equations, P1, P2, certificate, bound (6.38), sampled controller
#pragma once

#include "supervisor_free/certification.h"
#include "supervisor_free/consensus_gain.h"
#include "supervisor_free/convex_hull.h"
#include "supervisor_free/design_error.h"
#include "supervisor_free/faults.h"
#include "supervisor_free/graph.h"
#include "supervisor_free/healthy_design.h"
#include "supervisor_free/hinf_analysis.h"
#include "supervisor_free/hinf_consensus.h"
#include "supervisor_free/hinf_reconfiguration.h"
#include "supervisor_free/local_redesign.h"
#include "supervisor_free/output_regulation.h"
#include "supervisor_free/quadratic_switching.h"
#include "supervisor_free/reconfiguration.h"
#include "supervisor_free/reconfiguration_lmi.h"
#include "supervisor_free/riccati.h"
#include "supervisor_free/sdp.h"
#include "supervisor_free/stuck_compensation.h"
#include "supervisor_free/subspace.h"
#include "supervisor_free/switching.h"
#include "supervisor_free/switching_bounds.h"
