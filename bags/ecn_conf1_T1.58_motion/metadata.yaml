rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  duration:
    nanoseconds: 12640000000
  starting_time:
    nanoseconds_since_epoch: 0
  message_count: 633
  topics_with_message_count:
  - topic_metadata:
      name: /platform/odom
      type: nav_msgs/msg/Odometry
      serialization_format: cdr
      offered_qos_profiles: ''
      type_description_hash: ''
    message_count: 633
  compression_format: ''
  compression_mode: ''
  relative_file_paths:
  - ecn_conf1_T1.58_motion_0.mcap
  files:
  - path: ecn_conf1_T1.58_motion_0.mcap
    starting_time:
      nanoseconds_since_epoch: 0
    duration:
      nanoseconds: 12640000000
    message_count: 633
  custom_data: {}
  ros_distro: jazzy
