// A ch5_switched scenario -> the inputs of its chapter-5 off-line design, and where that design lives.
//
// The off-line design (Q1 or C1, valid for every graph of the scenario) is computed once by
// `fdir_design SCENARIO --ch5-offline` and stored in a file named by the scenario; agents load it
// and refuse a stale one (design_store.h). The file is design.ch5.design_file when given, else
// <scenario stem>.<quad|hull>.design.json next to the scenario file.
#pragma once

#include <string>

#include "design_store/design_store.h"
#include "fdir/scenario/scenario.h"

namespace fdir::design_store {

/// The model (of the first follower: chapter 5 assumes identical agents), Q, design.ch5 (F, Q2,
/// epsilon2, k2, M), every graph of topology.graphs (or the single graph) and the C1 objective point
/// x0 = ebar^a(t0) of the graph in force at t = 0 with the virtual states at the initial states.
/// @throws DesignStoreError when the scenario's method is not ch5_switched or its agents differ.
Ch5DesignInputs Ch5InputsOf(const scenario::Scenario& scenario);

/// The design file of `scenario` (see above; scenario.source locates "next to the scenario").
std::string Ch5DesignPath(const scenario::Scenario& scenario);

}  // namespace fdir::design_store
