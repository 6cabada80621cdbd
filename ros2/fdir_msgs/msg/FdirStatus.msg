# Agent i -> its neighbours and the monitor: what its FDI found and did.
# Wire type fdir_msgs::msg::dds_::FdirStatus_ (fdir-team --naming ros2); field for field idl/fdir_msgs.idl fdir_msgs::FdirStatus.
int32 vehicle
int64 step
float64 t
int32 event
int32 fdi_mode
int32 m
int32[6] fault_type
float64[6] effectiveness
float64[6] bound
float64[6] stuck_value
float64[6] confidence
float64 t_fault
float64 t_detected
float64 t_reconfigured
float64 solve_ms
int32 n
float64[144] p  # 12 x 12; P in the IDL (ROS 2 field names are lower case; CDR carries no names)
float64[72] k  # 6 x 12; K in the IDL (ROS 2 field names are lower case; CDR carries no names)
float64 certificate
int32 design_mode
int32 certified
float64 team_margin  # the team certificate's margin of the gain in force (NaN: none)
int32 team_state  # TeamCertCode
int32 team_evaluations  # team certificates computed for this report (search included)
uint8[160] team_reason  # text, NUL-terminated (char[] in the IDL): why the gain in force is in force
int32 stuck_choice  # StuckChoiceCode: what the team's steady-error prediction chose
float64 steady_rate_compensated  # the team's predicted steady cost rate with the design's ubar (NaN: none)
float64 steady_rate_uncompensated  # ... without stuck compensation (NaN: none)
float64 probe_energy  # the FDI's dither added to the commands so far: sum |d|^2 dt
float64 probe_time  # s with a dither on some channel
float64 probe_peak  # largest |d| entry
int32 probes  # dither onsets (a channel's dither going from off to on)
uint64 run_id  # the sender's run (RunIdentity, chosen at launch; 0: none)
