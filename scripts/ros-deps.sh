#!/usr/bin/env bash
# ROS 1 from Debian 12 (rospy, roscore, the message packages), installed only when missing,
# and made importable from the project's virtual environment through a .pth file.
set -euo pipefail
VENV=${1:-.venv}
PKGS="ros-core python3-rospy python3-std-msgs python3-geometry-msgs python3-sensor-msgs \
python3-visualization-msgs python3-trajectory-msgs python3-tf2-msgs python3-genpy python3-genmsg python3-actionlib python3-actionlib-msgs \
iproute2"
missing=""
for p in $PKGS; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "installing ROS 1 packages:$missing"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing
fi
site=$("$VENV/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
# Appended after the venv's own packages, so pinned versions there always win.
echo /usr/lib/python3/dist-packages > "$site/marcer-ros-debian.pth"
"$VENV/bin/python" -c 'import rospy, std_msgs.msg, sensor_msgs.msg, visualization_msgs.msg, trajectory_msgs.msg, tf2_msgs.msg, actionlib, actionlib_msgs.msg, genpy.dynamic'
echo "rospy is importable from $VENV"
