# mooring_node parameters (mooring_node --ros-args --params-file THIS, or ros2 run mooring_ros mooring_node --ros-args --params-file THIS)
mooring_node:
  ros__parameters:
    # mooring YAML path, or the name of a shipped config (required)
    config: "oc4_semisubmersible"
    # odometry (nav_msgs/Odometry on platform/odom) or pose_twist (PoseStamped on platform/pose + TwistStamped on platform/twist)
    input: "odometry"
    # frame id of the world (REP-103, z up, still water level at 0)
    world_frame: "world"
    # frame id of the platform body
    platform_frame: "platform"
    # input: advance exactly to each input stamp and answer it; timer: advance at `rate` Hz on the node clock from the latest input
    tick: "input"
    # timer tick rate, Hz
    rate: 20.0
    # dynamic or quasi-static ('' = the config's solver.mode)
    mode: ""
    # central_difference, rkn, abm, rk4 or generalized_alpha ('' = the config's)
    integrator: ""
    # equilibrium, relaxation or unrelaxed: how the lines start (at the first input and after a reset or a restart; '' = the config's start_up.method)
    start_up: ""
    # internal solver step, s: left out = the config's solver.dt; 0 = automatic (0.8 of the
    # stable limit, as solver.dt 0 and simulate --dt 0)
    # dt: 0.0
    # at least this many integrator steps per tick (0 = as many as dt needs)
    substeps: 0
    # publish outputs every N-th tick
    publish_every: 1
    # publish mooring/markers every N-th published tick (building them costs more than the solver step; RViz needs no 100 Hz)
    markers_every: 5
    # history depth of every publisher and subscription
    qos_depth: 100
    # reliable or best_effort
    qos_reliability: "reliable"
    # platform: wrench in platform axes (frame platform_frame); world: world-aligned axes (frame world_frame); the moment is about the platform origin in both
    wrench_axes: "platform"
    # /diagnostics says STALE after this long without any input (s, wall clock; 0 = never)
    input_timeout: 2.0
    # an input stamp further than this after the last (s) restarts from static equilibrium
    max_stamp_gap: 1.0
    # largest accepted | |q| - 1 | of an input orientation
    quaternion_tolerance: 0.01
    # pose_twist: a twist older than this (s) than its pose is missing
    twist_timeout: 0.1
    # reject poses that would stretch a line taut beyond this strain; a tension beyond EA times it is a solver divergence
    breaking_strain: 0.05
    # reject an input whose implied fairlead speed (m/s) is beyond this: its twist, or the mean speed from the previous input
    max_fairlead_speed: 20.0
    # reject an input whose implied fairlead acceleration (m/s^2) along the solver's path from the previous input is beyond this
    max_fairlead_acceleration: 200.0
    # reject an input that puts a fairlead higher than this above the still water level, m (below the seabed is always rejected)
    max_fairlead_height: 30.0
    # tension at the red end of the marker colours, N (0 = twice the largest static fairlead tension)
    tension_color_max: 0.0
    # Python's garbage collector: default (Python's own, which may pause any tick) or between_ticks (after start-up the heap is frozen and automatic collection off; the young objects are collected after each tick's outputs, the rest with each /diagnostics report)
    gc: "default"
    # pin the node's process to these CPUs: a CPU number (1), a list ([0, 1]) or a string ('0,1'); unset = any
    # cpu_affinity: 1
    # record the run to this rosbag2 (MCAP) directory ('' = off)
    record_path: ""
    # log live to Rerun: '' = off, 'spawn' (a local viewer), 'connect' (a viewer already running on this machine) or a .rrd file path
    rerun: ""
    use_sim_time: false
