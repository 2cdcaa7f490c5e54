rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  duration:
    nanoseconds: 200000000000
  starting_time:
    nanoseconds_since_epoch: 0
  message_count: 2001
  topics_with_message_count:
  - topic_metadata:
      name: /platform/odom
      type: nav_msgs/msg/Odometry
      serialization_format: cdr
      offered_qos_profiles: ''
      type_description_hash: ''
    message_count: 2001
  compression_format: ''
  compression_mode: ''
  relative_file_paths:
  - oc4_semisubmersible_motion_0.mcap
  files:
  - path: oc4_semisubmersible_motion_0.mcap
    starting_time:
      nanoseconds_since_epoch: 0
    duration:
      nanoseconds: 200000000000
    message_count: 2001
  custom_data: {}
  ros_distro: jazzy
