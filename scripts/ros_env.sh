# Source me: loopback-only ROS 2 settings for every process started here (tests, demo, bench).
_here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export RMW_IMPLEMENTATION=rmw_fastrtps_cpp
export FASTRTPS_DEFAULT_PROFILES_FILE="$_here/config/fastdds_localhost.xml"
export FASTDDS_DEFAULT_PROFILES_FILE="$_here/config/fastdds_localhost.xml"
# a fresh domain per session (0..101 are the portable ROS 2 domain ids)
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-$(( (RANDOM % 100) + 1 ))}"
unset _here
