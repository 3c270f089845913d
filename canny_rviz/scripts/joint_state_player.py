#!/usr/bin/env python3
"""Joint-state source of the canny_planner demo.

Publishes sensor_msgs/JointState on /joint_states for every movable,
non-mimic joint of robot_description (robot_state_publisher computes the
mimic joints), at ~rate Hz:
- at rest it holds a state: 0 clamped into each joint's limits, or ~initial
  ({joint: value}), or the last state received on /canny_rviz/hold;
- a trajectory_msgs/JointTrajectory on /canny_rviz/play is played back in
  real time, interpolating linearly in joint values between waypoints by
  time_from_start (what the planner certified); afterwards the last waypoint
  is held. An empty trajectory stops playback where it is.
The planner panel publishes both topics; `rostopic pub` works as well.
"""
import bisect
import threading
import xml.etree.ElementTree as ET

import rospy
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory

MOVABLE = ('revolute', 'continuous', 'prismatic')


def movable_joints(urdf_xml):
    """[(name, lower, upper)] of the movable, non-mimic joints in URDF order."""
    root = ET.fromstring(urdf_xml)
    out = []
    for j in root.findall('joint'):
        if j.get('type') not in MOVABLE or j.find('mimic') is not None:
            continue
        lo, hi = float('-inf'), float('inf')
        lim = j.find('limit')
        if j.get('type') != 'continuous' and lim is not None:
            lo = float(lim.get('lower', '0'))
            hi = float(lim.get('upper', '0'))
        out.append((j.get('name'), lo, hi))
    return out


def sample(times, points, t):
    """Joint values at time t of a piecewise linear path through `points` at `times`."""
    if t <= times[0]:
        return list(points[0])
    if t >= times[-1]:
        return list(points[-1])
    k = bisect.bisect_right(times, t)
    t0, t1 = times[k - 1], times[k]
    a = 0.0 if t1 <= t0 else (t - t0) / (t1 - t0)
    return [p + a * (q - p) for p, q in zip(points[k - 1], points[k])]


class Player:
    def __init__(self):
        urdf = rospy.get_param('robot_description')
        self.joints = movable_joints(urdf)
        initial = rospy.get_param('~initial', {})
        self.state = {}
        for name, lo, hi in self.joints:
            self.state[name] = min(max(float(initial.get(name, 0.0)), lo), hi)
        self.lock = threading.Lock()
        self.playing = None  # (start time, names, times, points)
        self.pub = rospy.Publisher('/joint_states', JointState, queue_size=10)
        rospy.Subscriber('/canny_rviz/hold', JointState, self.on_hold, queue_size=1)
        rospy.Subscriber('/canny_rviz/play', JointTrajectory, self.on_play, queue_size=1)
        rate = rospy.get_param('~rate', 30.0)
        self.timer = rospy.Timer(rospy.Duration(1.0 / rate), self.tick)

    def on_hold(self, msg):
        with self.lock:
            self.playing = None
            for name, value in zip(msg.name, msg.position):
                if name in self.state:
                    self.state[name] = value

    def on_play(self, msg):
        with self.lock:
            if not msg.points:
                self.playing = None
                return
            unknown = [n for n in msg.joint_names if n not in self.state]
            if unknown:
                rospy.logwarn('joint_state_player: trajectory names unknown joints %s', unknown)
                return
            times = [p.time_from_start.to_sec() for p in msg.points]
            if any(b < a for a, b in zip(times, times[1:])):
                rospy.logwarn('joint_state_player: time_from_start decreases; not playing')
                return
            points = [list(p.positions) for p in msg.points]
            self.playing = (rospy.Time.now(), list(msg.joint_names), times, points)
            rospy.loginfo('joint_state_player: playing %d waypoints over %.2f s', len(points), times[-1])

    def tick(self, _event):
        with self.lock:
            if self.playing is not None:
                t0, names, times, points = self.playing
                t = (rospy.Time.now() - t0).to_sec()
                for name, value in zip(names, sample(times, points, t)):
                    self.state[name] = value
                if t >= times[-1]:
                    self.playing = None
            msg = JointState()
            msg.header.stamp = rospy.Time.now()
            msg.name = [n for n, _, _ in self.joints]
            msg.position = [self.state[n] for n in msg.name]
        self.pub.publish(msg)


if __name__ == '__main__':
    rospy.init_node('joint_state_player')
    Player()
    rospy.spin()
