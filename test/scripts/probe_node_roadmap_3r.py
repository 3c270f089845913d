#!/usr/bin/env python3
"""rostest probe: plan requests of a 3-DOF arm answered by the silhouette roadmap."""
import unittest

import rospy
import rostest
from canny_msgs.srv import BuildRoadmap, CheckPath, GetRoadmap, PlanPath, PlanPathRequest
from sensor_msgs.msg import JointState
from visualization_msgs.msg import Marker, MarkerArray

NODE = '/canny_planner'
JOINTS = ['joint1', 'joint2', 'joint3']
EAST_ROOM = [1.0, 0.2, -0.3]
EAST_ROOM2 = [2.2, -0.4, 0.5]
WEST_ROOM = [-1.0, 0.0, 0.0]


def js(values):
    return JointState(name=list(JOINTS), position=list(values))


class NodeRoadmap3R(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        for s in ('plan_path', 'check_path', 'get_roadmap', 'build_roadmap'):
            rospy.wait_for_service(NODE + '/' + s, timeout=60)
        cls.plan = rospy.ServiceProxy(NODE + '/plan_path', PlanPath)
        cls.check_path = rospy.ServiceProxy(NODE + '/check_path', CheckPath)
        cls.get_roadmap = rospy.ServiceProxy(NODE + '/get_roadmap', GetRoadmap)
        cls.build = rospy.ServiceProxy(NODE + '/build_roadmap', BuildRoadmap)

    def test_a_the_roadmap_is_certified_with_two_components(self):
        res = self.build(planner='roadmap', wait=True, force=False)
        self.assertEqual(res.error_code, res.SUCCESS, res.message)
        st = self.get_roadmap(planner='roadmap', include_graph=False)
        self.assertEqual(st.state, 'ready')
        self.assertEqual(st.stats.planner, 'roadmap')
        self.assertEqual(st.stats.dimension, 3)
        self.assertTrue(st.stats.certified, st.message)
        self.assertEqual(st.stats.components, 2)
        self.assertGreater(st.stats.slices, 0)

    def plan_by_roadmap(self, start, goal, code, direct_ok=False):
        """A plan_path request answered by the silhouette roadmap with `code`, certified
        (or, with `direct_ok`, by the straight segment, which the planner tries first:
        each room is nearly convex in joint space, so its pairs are joined straight)."""
        res = self.plan(PlanPathRequest(start=js(start), goal=js(goal), planner='roadmap',
                                        allowed_planning_time=120))
        self.assertEqual(res.error_code, getattr(res, code), res.message)
        self.assertTrue(res.certified, res.message)
        if direct_ok and res.message.startswith('direct segment'):
            self.assertEqual(len(res.trajectory.points), 2, res.message)
        else:
            self.assertIn('silhouette roadmap', res.message)
        return res

    def test_b_feasible_request_gets_a_certified_roadmap_path(self):
        res = self.plan_by_roadmap(EAST_ROOM, EAST_ROOM2, 'SUCCESS', direct_ok=True)
        pts = res.trajectory.points
        self.assertGreaterEqual(len(pts), 2)
        for point, request in ((pts[0], EAST_ROOM), (pts[-1], EAST_ROOM2)):
            for j, (a, b) in enumerate(zip(point.positions, request)):
                self.assertAlmostEqual(a, b, places=9, msg=JOINTS[j])
        rep = self.check_path(trajectory=res.trajectory)
        self.assertFalse(rep.colliding, rep.message)
        self.assertTrue(rep.certified, rep.message)

    def test_c_request_across_a_post_is_a_certified_no_path(self):
        res = self.plan_by_roadmap(EAST_ROOM, WEST_ROOM, 'NO_PATH_EXISTS')
        self.assertIn('different components', res.message)
        self.assertEqual(len(res.trajectory.points), 0)

    def test_d_roadmap_markers(self):
        msg = rospy.wait_for_message(NODE + '/roadmap_markers', MarkerArray, timeout=60)
        self.assertEqual(msg.markers[0].action, Marker.DELETEALL)
        seen, lines = set(), 0
        for m in msg.markers[1:]:
            self.assertNotIn((m.ns, m.id), seen)
            seen.add((m.ns, m.id))
            if m.type == Marker.LINE_LIST:
                self.assertEqual(len(m.points) % 2, 0, m.ns)
                lines += len(m.points) // 2
        self.assertGreater(lines, 100)


if __name__ == '__main__':
    rospy.init_node('probe_node_roadmap_3r')
    rostest.rosrun('canny_tests', 'node_roadmap_3r', NodeRoadmap3R)
