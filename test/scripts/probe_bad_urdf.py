#!/usr/bin/env python3
"""rostest probe: the node survives a malformed or empty URDF and says why."""
import unittest

import rospy
import rostest
from canny_msgs.srv import CheckState, CheckStateRequest
from sensor_msgs.msg import JointState


class BadUrdf(unittest.TestCase):
    def test_check_state_reports_model_not_loaded(self):
        rospy.wait_for_service('/canny_planner/check_state', timeout=30)
        call = rospy.ServiceProxy('/canny_planner/check_state', CheckState)
        req = CheckStateRequest(state=JointState(name=['j1'], position=[0.0]))
        res = call(req)
        self.assertEqual(res.error_code, res.ROBOT_MODEL_NOT_LOADED)
        self.assertIn('robot_description', res.message)
        # What is wrong with it (~reason: a part of the message the test expects).
        self.assertIn(rospy.get_param('~reason', ''), res.message)
        # Still serving: a second call gets the same clear answer.
        self.assertEqual(call(req).error_code, res.ROBOT_MODEL_NOT_LOADED)


if __name__ == '__main__':
    rospy.init_node('probe_bad_urdf')
    rostest.rosrun('canny_tests', 'node_bad_urdf', BadUrdf)
