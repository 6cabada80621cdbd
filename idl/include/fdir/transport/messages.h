// Plain C++ mirrors of the message types in idl/fdir_msgs.idl.
//
// Processes only ever see these structs: the vendor types that fastddsgen and
// idlc generate stay inside the backend adapters (transport/src/*). Every field
// here has the same name, order and width as in the IDL so that the adapters
// are a straight copy. Arrays are fixed-size (kMaxStates, kMaxInputs) with the
// used length carried in n / m, because both vendors interoperate reliably only
// on plain final structs of primitives and fixed arrays.
#pragma once

#include <array>
#include <cstdint>

namespace fdir::transport {

inline constexpr int kMaxStates = 12;  // n of one vehicle model (augmented states stay agent-side)
inline constexpr int kMaxInputs = 6;   // m of one vehicle model
inline constexpr int kMaxVehicles = 64;  // ids 0..63: lost/pinned sets are 64-bit masks

using StateArray = std::array<double, kMaxStates>;
using InputArray = std::array<double, kMaxInputs>;

/// Plant -> agent i (topic MeasurementTopic(i)): the vehicle's own measured state at step k.
struct Measurement {
  int32_t vehicle = 0;
  int64_t step = 0;
  double t = 0.0;          // simulated time of step k, s
  int32_t n = 0;
  StateArray x{};
  uint64_t lost_mask = 0;  // bit j set: the plant has declared vehicle j lost
  // FaultApplied records of this vehicle the plant has published up to and
  // including this step: an oracle FDI takes them all before it acts on step k.
  int32_t faults_applied = 0;
  // Graphs in force so far (GraphState.seq of the current one; 0: the scenario's
  // first): a vehicle applies NeighbourSet seq before it acts on step k.
  int32_t graph_seq = 0;
  // The command the plant held over step k - 1 to k: the one of step held_step (k - 1 when it came
  // in time; older when Command(k - 1) was late or rejected, realtime; -1: none yet, u_held zero).
  // An FDI compares the motion with this command, not with the one it sent.
  int64_t held_step = -1;
  int32_t m = 0;
  InputArray u_held{};
  uint64_t run_id = 0;         // the sender's run (stamped by the transport; 0: none)
};

/// Agent i -> the agents that listen to it (topic StateTopic(i)): its shared state at step k.
/// The leader also carries its input u_0, which every follower feeds forward (k_i0 u_0).
struct VehicleState {
  int32_t vehicle = 0;
  int64_t step = 0;
  double t = 0.0;
  int32_t n = 0;
  StateArray x{};
  int32_t m = 0;           // > 0 only on the leader's messages
  InputArray u0{};
  // FdirStatus reports the sender has published before this state: a listener
  // applies them all before it computes this step (deterministic lockstep).
  int32_t fdir_reports = 0;
  uint64_t run_id = 0;         // the sender's run (stamped by the transport; 0: none)
};

/// Agent i -> plant (topic CommandTopic(i)): actuator command for step k, held over [t_k, t_k+1).
struct Command {
  int32_t vehicle = 0;
  int64_t step = 0;
  int32_t m = 0;
  InputArray u{};
  uint64_t run_id = 0;         // the sender's run (stamped by the transport; 0: none)
};

/// Plant -> monitor (topic kPlantTruthTopic): ground truth, never read by agents.
struct PlantTruth {
  int32_t vehicle = 0;
  int64_t step = 0;
  double t = 0.0;
  int32_t n = 0;
  StateArray x{};
  int32_t m = 0;
  InputArray u_commanded{};  // the command the plant held over step k
  InputArray u_applied{};    // what the actuators produced (after faults)
  int64_t command_step = -1;  // the step u_commanded was sent for (< step: Command(step) was late; -1: none yet)
  uint64_t run_id = 0;         // the sender's run (stamped by the transport; 0: none)
};

/// Agent i -> monitor (topic kTelemetryTopic): what the controller computed at step k.
struct Telemetry {
  int32_t vehicle = 0;
  int64_t step = 0;
  double t = 0.0;
  int32_t n = 0;
  StateArray e{};            // consensus (or, for the leader, reference-tracking) error
  int32_t m = 0;
  InputArray u{};            // full command
  InputArray u_feedback{};   // feedback part K e (the part the team cost weighs)
  // The FDI's dither (excitation) this agent added to its commands through this step's: what it cost
  // (docs/design/fdi.md §5.2, fdi::ProbeAccount).
  double probe_energy = 0.0;   // sum over steps of |d|^2 dt (input units^2 s; with R = I its direct share of J)
  double probe_time = 0.0;     // s with a dither on some channel
  double probe_peak = 0.0;     // largest |d| entry (input units)
  int32_t probes = 0;          // dither onsets: a channel's dither going from off to on
  uint64_t run_id = 0;         // the sender's run (stamped by the transport; 0: none)
};

/// Agent or monitor -> plant (topic kParticipantStatusTopic): start-up handshake; follower ->
/// graph_switcher (kMatched): its readers for the in-neighbours of a pending operator switch are
/// matched (docs/architecture.md, Subscriptions follow the graph).
struct ParticipantStatus {
  int32_t vehicle = 0;       // vehicle id, or kMonitorId for the monitor
  int32_t state = 0;         // ParticipantState
  double certificate = 0.0;  // max Re eig of the certified closed loop (agents)
  std::array<char, 160> reason{};  // kFailed: why the process could not start, NUL-terminated
  int32_t graph_seq = 0;     // kMatched: NeighbourSet.seq of the pending switch; kRejoined: the step it resumes at
  uint64_t run_id = 0;         // the sender's run (stamped by the transport; 0: none)
};
inline constexpr int32_t kMonitorId = -1;
/// kCertifying (lockstep): the vehicle is running a team certificate inside the step the plant is at
/// (docs/design/team_certificate.md); sent every 100 ms, it keeps the plant from declaring it lost.
/// kAlive (lockstep, agent -> plant): still there, waiting for its neighbours; the plant's silence
/// clock for the vehicle restarts (a vehicle is lost when silent, not when it waits for one that is).
/// kRejoined (agent -> plant, monitor): a restarted agent rebuilt from its persisted state takes its
/// vehicle back; `graph_seq` carries the first step it computes (docs/design/restart.md). The plant
/// sends it the current measurement again; it is repeated every 200 ms until that measurement came.
enum ParticipantState : int32_t { kStarting = 0, kReady = 1, kDone = 2, kFailed = 3, kMatched = 4, kCertifying = 5, kAlive = 6,
                                  kRejoined = 7 };
/// How long a vehicle may be silent before the plant counts a stall (RunStatus.stalled_mask).
inline constexpr double kStallAfterSeconds = 1.0;

/// Plant -> everyone (topic kRunStatusTopic): the run's phase and clock.
struct RunStatus {
  int32_t state = 0;         // RunState
  int64_t step = 0;          // last step published
  int64_t steps_total = 0;
  double t = 0.0;
  uint64_t lost_mask = 0;
  int64_t deadline_misses = 0;
  double wall_seconds = 0.0; // wall time from start to finish of the stepping
  // bit j set: vehicle j has been silent (no command, no kAlive) for kStallAfter or longer and is
  // not (yet) lost: a stall, tolerated up to timing.lost_timeout.
  uint64_t stalled_mask = 0;
  uint64_t run_id = 0;         // the sender's run (stamped by the transport; 0: none)
};
/// kHeld (lockstep): running, but held before step `step` until a pending operator switch is given
/// its step or withdrawn (graph_switcher_node.h).
enum RunState : int32_t { kWaiting = 0, kRunning = 1, kFinished = 2, kAborted = 3, kHeld = 4 };

/// Agent i -> its neighbours and the monitor (topic FdirStatusTopic(i)): what its
/// FDI found and what it did about it. Every report carries, per actuator, the
/// fault type, Γ̂ (0 on lost channels), ξ_M, the stuck value and the confidence,
/// and the gain K_i in force with its Lyapunov matrix P_i. A neighbour applies only
/// certified reconfigurations (kFdirReconfigured, chapter 3): its later designs use
/// K_i and B diag(Γ̂_i) built from `effectiveness` (thesis section 3.2.3,
/// docs/design/ch3.md §7); P_i is recorded by the monitor, not used by neighbours.
struct FdirStatus {
  int32_t vehicle = 0;
  int64_t step = 0;
  double t = 0.0;
  int32_t event = 0;         // FdirEvent
  int32_t fdi_mode = 0;      // FdiModeId
  int32_t m = 0;
  std::array<int32_t, kMaxInputs> fault_type{};  // per actuator: FaultTypeId
  InputArray effectiveness{};  // Γ̂^k (LOE), 1 healthy, 0 outage/stuck
  InputArray bound{};          // ξ_M^k
  InputArray stuck_value{};    // û^k (stuck)
  InputArray confidence{};     // FDI confidence in [0, 1] per actuator
  double t_fault = 0.0;        // when the fault began (estimated by the FDI, or the oracle's truth)
  double t_detected = 0.0;
  double t_reconfigured = 0.0; // NaN until a gain was applied
  double solve_ms = 0.0;
  int32_t n = 0;
  std::array<double, kMaxStates * kMaxStates> P{};  // P_i, n x n, row-major
  std::array<double, kMaxInputs * kMaxStates> K{};  // K_i in force, m x n, row-major
  double certificate = 0.0;    // max Re eig of the certified local closed loop
  int32_t design_mode = 0;     // DesignModeId of the gain in force
  int32_t certified = 0;       // 1: the gain in force was certified for this report
  double team_margin = 0.0;    // team certificate's margin of the gain in force (NaN: none computed)
  int32_t team_state = 0;      // TeamCertCode
  int32_t team_evaluations = 0;  // team certificates computed for this report (search included)
  std::array<char, 160> team_reason{};  // why the gain in force is in force, NUL-terminated
  int32_t stuck_choice = 0;    // StuckChoiceCode (issue 14 item 3): what the team's steady-error prediction chose
  double steady_rate_compensated = 0.0;    // team-predicted steady cost rate with the design's ubar (NaN: none)
  double steady_rate_uncompensated = 0.0;  // ... without stuck compensation (NaN: none)
  // The FDI's dither added to this vehicle's commands before this report's step (as in Telemetry).
  double probe_energy = 0.0;   // sum |d|^2 dt (input units^2 s)
  double probe_time = 0.0;     // s with a dither on some channel
  double probe_peak = 0.0;     // largest |d| entry
  int32_t probes = 0;          // dither onsets
  uint64_t run_id = 0;         // the sender's run (stamped by the transport; 0: none)
};
/// FdirStatus.team_state: what the team certificate (docs/design/team_certificate.md) decided.
enum TeamCertCode : int32_t {
  kTeamNone = 0,       // no team certificate (not a chapter-3 re-design, or off)
  kTeamCommitted = 1,  // the proposed gain was team-certified and committed by every vehicle
  kTeamSearched = 2,   // the local gain was rejected; a searched gain was team-certified and committed
  kTeamRejected = 3,   // no team-certified gain found: the gain in force is kept
  kTeamDropped = 4,    // the session was dropped (late proposal, lost vehicle, no convergence): gain kept
  kTeamCooperative = 5,  // own rows could not: a searched gain with the links re-tuned was committed (next step)
  kTeamRetuned = 6,    // this vehicle's gain was re-tuned by a neighbour's committed proposal
};
/// FdirStatus.stuck_choice: the stuck compensation put in force with a team-certified re-design
/// (docs/design/team_certificate.md §5.2): both candidates' steady cost rates, predicted by the team.
enum StuckChoiceCode : int32_t {
  kStuckNotEvaluated = 0,  // no stuck channel, or no team-certified re-design
  kStuckCompensated = 1,   // the design's ubar is in force
  kStuckUncompensated = 2, // no ubar is in force
};
enum FdirEvent : int32_t { kFdirDetected = 1, kFdirIsolated = 2, kFdirReconfigured = 3, kFdirUncertified = 4, kFdirCleared = 5 };
enum FaultTypeId : int32_t { kChannelHealthy = 0, kChannelLoe = 1, kChannelOutage = 2, kChannelStuck = 3, kChannelAmbiguous = 4 };
enum FdiModeId : int32_t { kFdiEstimator = 0, kFdiOracle = 1 };
enum DesignModeId : int32_t { kDesignHealthy = 0, kDesignThesis = 1, kDesignLocal = 2 };

/// Operator (fault_inject) or scenario -> plant (topic kFaultCommandTopic): make
/// an actuator misbehave from simulated time t_apply (thesis §2.4).
struct FaultCommand {
  int64_t request_id = 0;      // chosen by the sender, echoed in the FaultAck
  int32_t vehicle = 0;
  int32_t actuator = 0;        // 1-based
  int32_t type = 0;            // FaultCommandType
  double effectiveness = 1.0;  // loe: in (0, 1]
  int32_t has_value = 0;       // stuck: 1 when `value` is given, else freeze at the current command
  double value = 0.0;
  int32_t apply_now = 1;       // 1: at the next step; 0: at t_apply
  double t_apply = 0.0;        // simulated time, s
  uint64_t run_id = 0;         // the sender's run (stamped by the transport; 0: none)
};
enum FaultCommandType : int32_t { kFaultLoe = 1, kFaultOutage = 2, kFaultStuck = 3, kFaultClear = 4 };

/// Plant -> everyone (topic kFaultAckTopic): the answer to one FaultCommand.
struct FaultAck {
  int64_t request_id = 0;
  int32_t accepted = 0;        // 1 accepted, 0 rejected (nothing changed)
  double t_apply = 0.0;        // when it will act (accepted)
  std::array<char, 160> reason{};  // rejected: why, NUL-terminated
  uint64_t run_id = 0;         // the sender's run (stamped by the transport; 0: none)
};

/// Plant -> everyone (topic kFaultAppliedTopic): a fault the plant applied at
/// step k (its ground-truth log). Only the agents' oracle FDIs read it (the monitor takes
/// the scenario's faults and the accepted FaultCommands instead).
struct FaultApplied {
  int64_t step = 0;
  double t = 0.0;
  int32_t vehicle = 0;
  int32_t actuator = 0;        // 1-based
  int32_t type = 0;            // FaultCommandType
  double effectiveness = 1.0;  // loe
  double stuck_value = 0.0;    // stuck: the frozen applied value
  int64_t request_id = -1;     // FaultCommand.request_id; -1 for a scenario fault
  int32_t scenario_index = -1; // index in the scenario's faults; -1 for a commanded fault
  uint64_t run_id = 0;         // the sender's run (stamped by the transport; 0: none)
};

inline constexpr int kMaxGraphEdges = 128;
inline constexpr int kGraphNameLength = 32;
using GraphName = std::array<char, kGraphNameLength>;

/// Switcher -> plant and monitor (topic kGraphStateTopic): the graph in force
/// from step_from on. Vehicles never read it: each learns its own NeighbourSet.
struct GraphState {
  int32_t seq = 0;             // 0, 1, 2, ... in switching order
  int32_t graph_index = 0;     // index in the scenario's topology.graphs
  GraphName name{};            // NUL-terminated
  int64_t step_from = 0;
  double t_switch = 0.0;       // simulated time of step_from
  int32_t directed = 1;
  int32_t edge_count = 0;
  std::array<int32_t, kMaxGraphEdges> edge_from{};  // edge k: edge_to[k] receives from edge_from[k]
  std::array<int32_t, kMaxGraphEdges> edge_to{};
  uint64_t run_id = 0;         // the sender's run (stamped by the transport; 0: none)
};

/// NeighbourSet.step_from and GraphState.step_from of an operator switch that waits for its
/// followers' match confirmations (subscribe to its in-neighbours; it is not in force; a lockstep
/// plant holds), and of one withdrawn (drop it).
inline constexpr int64_t kPendingStep = -1;
inline constexpr int64_t kWithdrawnStep = -2;

/// Switcher -> vehicle i (topic NeighbourSetTopic(i)): its in-neighbours in graph seq.
struct NeighbourSet {
  int32_t vehicle = 0;
  int32_t seq = 0;
  int64_t step_from = 0;
  double t_switch = 0.0;
  int32_t pinned = 0;          // 1: receives the leader
  int32_t count = 0;           // follower in-neighbours (leader excluded)
  std::array<int32_t, kMaxVehicles> in_neighbours{};
  uint64_t run_id = 0;         // the sender's run (stamped by the transport; 0: none)
};

/// Operator (graph_switch) -> switcher (topic kGraphSwitchCommandTopic).
struct GraphSwitchCommand {
  int64_t request_id = 0;
  GraphName graph{};           // a name of the scenario's topology.graphs, NUL-terminated
  int32_t apply_now = 1;       // 1: as soon as possible; 0: at t_apply
  double t_apply = 0.0;
  uint64_t run_id = 0;         // the sender's run (stamped by the transport; 0: none)
};

/// Switcher -> everyone (topic kGraphSwitchAckTopic): the answer to one GraphSwitchCommand.
struct GraphSwitchAck {
  int64_t request_id = 0;
  int32_t accepted = 0;
  double t_apply = 0.0;        // accepted: when it acts
  int32_t seq = 0;             // accepted: GraphState.seq of the new graph
  std::array<char, 160> reason{};  // rejected: why, NUL-terminated
  uint64_t run_id = 0;         // the sender's run (stamped by the transport; 0: none)
};

/// Agent i -> its communication neighbours (topic TeamCertTopic(i)): one chunk of one message of the
/// team-certificate protocol (supervisor_free::TeamCertMessage); a message longer than
/// kTeamCertChunkDoubles goes as several chunks in order (a writer's samples arrive in order).
inline constexpr int kTeamCertChunkDoubles = 64;
struct TeamCertChunk {
  int32_t vehicle = 0;         // sender
  int32_t to = 0;              // addressee
  int64_t session = 0;
  int32_t kind = 0;            // supervisor_free::TeamCertKind
  int32_t phase = 0;           // supervisor_free::TeamCertPhase
  int32_t step = 0;
  int64_t commit_step = 0;
  int32_t proposer = 0;
  int64_t seq = 0;             // the sender's chunk counter
  int32_t length = 0;          // doubles of the whole message
  int32_t offset = 0;          // index of this chunk's first double
  int32_t count = 0;           // doubles in this chunk
  std::array<double, kTeamCertChunkDoubles> data{};
  uint64_t run_id = 0;         // the sender's run (stamped by the transport; 0: none)
};

}  // namespace fdir::transport
