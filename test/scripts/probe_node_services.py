#!/usr/bin/env python3
"""rostest probe of canny_planner_node on a 2R arm beside one box."""
import math
import os
import threading
import time
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from canny_msgs.msg import BuildRoadmapTaskAction, BuildRoadmapTaskGoal, CollisionObject, Octomap
from diagnostic_msgs.msg import DiagnosticArray
from canny_msgs.srv import (BuildRoadmap, CheckPath, CheckState, GetRoadmap, PlanPath,
                            PlanPathRequest)
from geometry_msgs.msg import Point, Pose
from rosgraph_msgs.msg import Log
from sensor_msgs import point_cloud2
from sensor_msgs.msg import JointState, PointCloud2, PointField
from std_msgs.msg import Header
from shape_msgs.msg import Mesh, MeshTriangle, SolidPrimitive
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
from visualization_msgs.msg import Marker, MarkerArray

NODE = '/canny_planner'
JOINTS = ['joint1', 'joint2']
FREE = [math.pi / 2, 0.0]        # arm along +y
HIT = [0.0, 0.0]                 # arm along +x, through the box
FREE2 = [2.0, 0.3]
# From FREE the straight segment to AROUND sweeps link2 through the box (s in
# [0.63, 0.93]), so the roadmap answers (a free straight segment is tried first).
AROUND = [0.5, -2.2]
# The planner whose answers these checks read: the node's default, the
# silhouette roadmap. The cell decomposition has its own check (test_f2).
PLANNER = 'roadmap'
# A thin post between FREE and FREE2 (joint1 = 1.785 rad, 0.45 m out): link1
# passes through it for every joint1 near 1.785, while neither state touches
# it. joint1 cannot go round the other way (the block at +x, limits +-3.0), so
# with the post in place FREE and FREE2 lie in different components.
SEPARATOR = (-0.0957, 0.4397, 0.15)
SEPARATOR_SIZE = (0.05, 0.05, 0.3)


def js(values, names=JOINTS):
    return JointState(name=list(names), position=list(values))


def traj(points):
    t = JointTrajectory(joint_names=JOINTS)
    for i, p in enumerate(points):
        t.points.append(JointTrajectoryPoint(positions=list(p), time_from_start=rospy.Duration(i)))
    return t


def box_object(oid, xyz, op=CollisionObject.ADD, frame='world', size=(0.2, 0.2, 0.3)):
    o = CollisionObject()
    o.header.frame_id = frame
    o.id = oid
    o.operation = op
    o.pose.orientation.w = 1.0
    o.pose.position.x, o.pose.position.y, o.pose.position.z = xyz
    if op in (CollisionObject.ADD, CollisionObject.APPEND):
        o.primitives = [SolidPrimitive(type=SolidPrimitive.BOX, dimensions=list(size))]
        p = Pose()
        p.orientation.w = 1.0
        o.primitive_poses = [p]
    return o


class NodeServices(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        for s in ('check_state', 'check_path', 'plan_path', 'get_roadmap', 'build_roadmap'):
            rospy.wait_for_service(NODE + '/' + s, timeout=60)
        cls.check_state = rospy.ServiceProxy(NODE + '/check_state', CheckState)
        cls.check_path = rospy.ServiceProxy(NODE + '/check_path', CheckPath)
        cls.plan = rospy.ServiceProxy(NODE + '/plan_path', PlanPath)
        cls.get_roadmap = rospy.ServiceProxy(NODE + '/get_roadmap', GetRoadmap)
        cls.build = rospy.ServiceProxy(NODE + '/build_roadmap', BuildRoadmap)
        cls.objects = rospy.Publisher('/collision_object', CollisionObject, queue_size=10)
        cls.octomaps = rospy.Publisher('/octomap', Octomap, queue_size=2)
        cls.points = rospy.Publisher('/points', PointCloud2, queue_size=2)
        deadline = time.time() + 10
        while (cls.objects.get_num_connections() == 0 or cls.points.get_num_connections() == 0) \
                and time.time() < deadline:
            time.sleep(0.1)

    @staticmethod
    def ask_until(ask, done, timeout, period):
        """ask() again until done(answer) or `timeout` s (scene updates reach
        the node asynchronously); the last answer."""
        deadline = time.time() + timeout
        res = ask()
        while not done(res) and time.time() < deadline:
            time.sleep(period)
            res = ask()
        return res

    def wait_free(self, q, expected, timeout=10.0):
        return self.ask_until(lambda: self.check_state(state=js(q)), lambda r: r.free == expected, timeout, 0.1)

    def test_a_check_state_free_and_colliding(self):
        res = self.check_state(state=js(FREE))
        self.assertEqual(res.error_code, res.SUCCESS, res.message)
        self.assertTrue(res.free)
        self.assertGreater(res.rho, 0.0)
        res = self.check_state(state=js(HIT))
        self.assertEqual(res.error_code, res.SUCCESS, res.message)
        self.assertFalse(res.free)
        self.assertLess(res.rho, 0.0)
        self.assertTrue(any('block' in c for c in res.critical), res.critical)

    def test_b_bad_states_are_named(self):
        res = self.check_state(state=js([float('nan'), 0.0]))
        self.assertEqual(res.error_code, res.INVALID_ROBOT_STATE)
        self.assertIn('joint1', res.message)
        res = self.check_state(state=js([0.0], names=['joint1']))
        self.assertEqual(res.error_code, res.INVALID_ROBOT_STATE)
        self.assertIn('joint2', res.message)
        res = self.check_state(state=js([10.0, 0.0]))
        self.assertEqual(res.error_code, res.INVALID_ROBOT_STATE)
        self.assertIn('joint1', res.message)
        # A name the group does not have, in a state and in a plan request.
        res = self.check_state(state=js([0.0, 0.0], names=['joint1', 'elbow']))
        self.assertEqual(res.error_code, res.INVALID_ROBOT_STATE)
        self.assertIn('elbow', res.message)
        res = self.plan(PlanPathRequest(start=js(FREE), goal=js(FREE2, names=['joint1', 'elbow']),
                                        allowed_planning_time=5))
        self.assertEqual(res.error_code, res.INVALID_ROBOT_STATE, res.message)
        self.assertIn('elbow', res.message)
        # The node still answers.
        self.assertTrue(self.check_state(state=js(FREE)).free)

    def test_c_check_path_exact_report(self):
        res = self.check_path(trajectory=traj([FREE, [-math.pi / 2, 0.0]]))
        self.assertEqual(res.error_code, res.SUCCESS, res.message)
        self.assertTrue(res.colliding)
        self.assertTrue(res.intervals)
        self.assertGreater(res.first_contact, 0.0)
        self.assertLess(res.first_contact, 1.0)
        self.assertTrue(any(c.obstacle == 'block' for c in res.contacts), res.contacts)
        self.assertTrue(all(c.type in ('A', 'B', 'C') for c in res.contacts))
        res = self.check_path(trajectory=traj([FREE, FREE2]))
        self.assertEqual(res.error_code, res.SUCCESS, res.message)
        self.assertFalse(res.colliding)
        self.assertTrue(res.certified)
        res = self.check_path(trajectory=traj([FREE]))
        self.assertEqual(res.error_code, res.INVALID_MOTION_PLAN)

    def test_d_scene_updates_add_move_remove(self):
        self.objects.publish(box_object('probe_box', (0.0, 0.6, 0.15)))
        self.assertFalse(self.wait_free(FREE, False).free, 'ADD did not block the arm')
        self.objects.publish(box_object('probe_box', (5.0, 5.0, 0.15), op=CollisionObject.MOVE))
        self.assertTrue(self.wait_free(FREE, True).free, 'MOVE did not clear the arm')
        self.objects.publish(box_object('probe_box', (0.0, 0.6, 0.15), op=CollisionObject.MOVE))
        self.assertFalse(self.wait_free(FREE, False).free)
        self.objects.publish(box_object('probe_box', (0, 0, 0), op=CollisionObject.REMOVE))
        self.assertTrue(self.wait_free(FREE, True).free, 'REMOVE did not clear the arm')
        # An unknown frame is rejected: the scene does not change.
        self.objects.publish(box_object('ghost', (0.0, 0.6, 0.15), frame='no_such_frame'))
        time.sleep(1.5)
        self.assertTrue(self.check_state(state=js(FREE)).free)

    def plan_answer(self, start, goal):
        return self.plan(PlanPathRequest(start=js(start), goal=js(goal), planner=PLANNER,
                                         allowed_planning_time=120))

    def wait_plan(self, start, goal, code, timeout=60.0):
        return self.ask_until(lambda: self.plan_answer(start, goal), lambda r: r.error_code == code, timeout, 0.2)

    def test_d1_scene_updates_change_the_plan(self):
        res = self.plan_answer(FREE, FREE2)
        self.assertEqual(res.error_code, res.SUCCESS, res.message)
        # ADD the post between the two states: a certified NO_PATH_EXISTS.
        self.objects.publish(box_object('separator', SEPARATOR, size=SEPARATOR_SIZE))
        res = self.wait_plan(FREE, FREE2, res.NO_PATH_EXISTS)
        self.assertEqual(res.error_code, res.NO_PATH_EXISTS, 'ADD did not cut the path: ' + res.message)
        self.assertTrue(res.certified, res.message)
        self.assertIn('different components', res.message)
        # MOVE it out of reach: a path again, that replays free.
        self.objects.publish(box_object('separator', (5.0, 5.0, 0.15), op=CollisionObject.MOVE))
        res = self.wait_plan(FREE, FREE2, res.SUCCESS)
        self.assertEqual(res.error_code, res.SUCCESS, 'MOVE did not open the path: ' + res.message)
        self.assertFalse(self.check_path(trajectory=res.trajectory).colliding)
        # MOVE it back, then REMOVE it.
        self.objects.publish(box_object('separator', SEPARATOR, op=CollisionObject.MOVE))
        res = self.wait_plan(FREE, FREE2, res.NO_PATH_EXISTS)
        self.assertEqual(res.error_code, res.NO_PATH_EXISTS, 'MOVE back did not cut the path: ' + res.message)
        self.objects.publish(box_object('separator', (0, 0, 0), op=CollisionObject.REMOVE))
        res = self.wait_plan(FREE, FREE2, res.SUCCESS)
        self.assertEqual(res.error_code, res.SUCCESS, 'REMOVE did not open the path: ' + res.message)
        self.assertTrue(res.certified, res.message)

    def test_d2_huge_mesh_is_refused(self):
        # 250,000 triangles (beyond the node's 200,000): refused with a reason,
        # the scene stays as it was and the node keeps answering.
        o = CollisionObject()
        o.header.frame_id = 'world'
        o.id = 'huge_mesh'
        o.operation = CollisionObject.ADD
        o.pose.orientation.w = 1.0
        n = 250000
        verts = [Point(0.0, 0.6, 0.1), Point(0.1, 0.6, 0.1), Point(0.0, 0.7, 0.1), Point(0.0, 0.6, 0.2)]
        tri = [MeshTriangle(vertex_indices=[0, 1, 2]), MeshTriangle(vertex_indices=[0, 3, 1]),
               MeshTriangle(vertex_indices=[0, 2, 3]), MeshTriangle(vertex_indices=[1, 3, 2])]
        o.meshes = [Mesh(vertices=verts, triangles=tri * (n // 4))]
        p = Pose()
        p.orientation.w = 1.0
        o.mesh_poses = [p]
        logs = []
        sub = rospy.Subscriber('/rosout', Log, lambda m: logs.append(m.msg))
        time.sleep(1.0)
        self.objects.publish(o)
        deadline = time.time() + 20
        while not any('huge_mesh' in m and 'at most 200000 triangles' in m for m in logs) and time.time() < deadline:
            time.sleep(0.2)
        sub.unregister()
        self.assertTrue(any('huge_mesh' in m and 'at most 200000 triangles' in m for m in logs),
                        'no rejection naming the mesh and the limit in the log')
        self.assertTrue(self.check_state(state=js(FREE)).free, 'the huge mesh was not refused')
        res = self.plan(PlanPathRequest(start=js(FREE), goal=js(FREE2), planner=PLANNER, allowed_planning_time=60))
        self.assertEqual(res.error_code, res.SUCCESS, res.message)

    def test_e_octomap_blocks(self):
        path = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'scenes',
                            'mesh_and_octree.bt')
        data = open(os.path.realpath(path), 'rb').read()
        payload = data[data.index(b'\ndata\n') + 6:]
        m = Octomap()
        m.header.frame_id = 'world'
        m.origin.position.x, m.origin.position.y = -0.2, 0.5
        m.origin.orientation.w = 1.0
        m.binary = True
        m.id = 'OcTree'
        m.resolution = 0.05
        m.data = [b - 256 if b > 127 else b for b in payload]
        m.object_id = 'probe_octree'
        self.octomaps.publish(m)
        self.assertFalse(self.wait_free(FREE, False).free, 'the OctoMap did not block the arm')
        rep = self.check_path(trajectory=traj([FREE, FREE2]))
        self.assertTrue(rep.colliding, 'the OctoMap did not block the path that was free before')
        empty = Octomap(header=m.header, origin=m.origin, binary=True, id='OcTree', resolution=0.05,
                        data=[], object_id='probe_octree')
        self.octomaps.publish(empty)
        self.assertTrue(self.wait_free(FREE, True).free, 'an empty OctoMap did not clear it')
        self.assertFalse(self.check_path(trajectory=traj([FREE, FREE2])).colliding)

    def test_e2_point_cloud_blocks(self):
        # A cloud of returns around (0, 0.6, 0.15), on the arm pointing along +y,
        # in a frame the node knows; NaN returns (organized clouds) are skipped.
        header = Header(frame_id='world', stamp=rospy.Time.now())
        pts = [(0.02 * i - 0.05, 0.55 + 0.02 * j, 0.1 + 0.02 * k)
               for i in range(6) for j in range(6) for k in range(6)]
        pts.append((float('nan'), 0.0, 0.0))
        self.points.publish(point_cloud2.create_cloud_xyz32(header, pts))
        self.assertFalse(self.wait_free(FREE, False).free, 'the point cloud did not block the arm')
        # A cloud without a z field is rejected and the scene stays as it was.
        xy = [PointField('x', 0, PointField.FLOAT32, 1), PointField('y', 4, PointField.FLOAT32, 1)]
        self.points.publish(point_cloud2.create_cloud(header, xy, [(0.0, 0.6)]))
        time.sleep(1.5)
        self.assertFalse(self.check_state(state=js(FREE)).free)
        # An empty cloud clears it.
        self.points.publish(point_cloud2.create_cloud_xyz32(header, []))
        self.assertTrue(self.wait_free(FREE, True).free, 'an empty point cloud did not clear it')

    def test_f_plan_requests(self):
        req = PlanPathRequest(start=js(HIT), goal=js(FREE), planner=PLANNER, allowed_planning_time=5)
        res = self.plan(req)
        self.assertEqual(res.error_code, res.START_STATE_IN_COLLISION, res.message)
        self.assertIn('block', res.message)
        res = self.plan(PlanPathRequest(start=js(FREE), goal=js(HIT), allowed_planning_time=5))
        self.assertEqual(res.error_code, res.GOAL_IN_COLLISION, res.message)
        res = self.plan(PlanPathRequest(start=js(FREE), goal=js([float('nan'), 0]), allowed_planning_time=5))
        self.assertEqual(res.error_code, res.INVALID_ROBOT_STATE)
        res = self.plan(PlanPathRequest(start=js(FREE), goal=js(FREE2), planner='bogus'))
        self.assertNotEqual(res.error_code, res.SUCCESS)
        self.assertIn('bogus', res.message)
        # Timed out: a forced rebuild of the silhouette roadmap (about 0.2 s
        # on this scene) cannot finish within a millisecond.
        self.build(planner=PLANNER, wait=False, force=True)
        res = self.plan(PlanPathRequest(start=js(FREE), goal=js(FREE2), planner=PLANNER,
                                        allowed_planning_time=0.001))
        self.assertEqual(res.error_code, res.TIMED_OUT, res.message)
        # Other services keep answering during the build.
        answers = []
        workers = [threading.Thread(target=lambda: answers.append(self.check_state(state=js(FREE)).free))
                   for _ in range(4)]
        for w in workers:
            w.start()
        for w in workers:
            w.join(30)
        self.assertEqual(answers, [True] * 4)
        # Feasible: wait for the roadmap, plan, replay through the exact checker.
        res = self.plan(PlanPathRequest(start=js(FREE), goal=js(AROUND), planner=PLANNER,
                                        allowed_planning_time=300))
        self.assertEqual(res.error_code, res.SUCCESS, res.message)
        self.assertTrue(res.certified)
        pts = res.trajectory.points
        self.assertGreaterEqual(len(pts), 2)
        self.assertEqual(res.trajectory.joint_names, JOINTS)
        times = [p.time_from_start.to_sec() for p in pts]
        self.assertTrue(all(b > a for a, b in zip(times, times[1:])), times)
        for a, b in zip(pts, pts[1:]):
            dt = (b.time_from_start - a.time_from_start).to_sec()
            for j in range(2):
                self.assertLessEqual(abs(b.positions[j] - a.positions[j]) / dt, 2.0 + 1e-6)
        rep = self.check_path(trajectory=res.trajectory)
        self.assertFalse(rep.colliding, rep.message)
        self.assertTrue(rep.certified)
        self.assertIn('silhouette roadmap', res.message)
        st = self.get_roadmap(planner=PLANNER, include_graph=False)
        self.assertEqual(st.state, 'ready')
        self.assertEqual(st.stats.planner, PLANNER)
        self.assertGreater(st.stats.slices, 0)
        self.assertTrue(st.stats.certified, st.message)
        # Infeasible: at joint1 = 0 link1 overlaps the block whatever joint2 does,
        # and joint1 cannot wrap (limits +-3.0), so the arm cannot get from +y
        # to -y: start and goal lie in the roadmap's two components.
        self.assertEqual(st.stats.components, 2)
        res = self.plan(PlanPathRequest(start=js(FREE), goal=js([-math.pi / 2, 0.0]), planner=PLANNER,
                                        allowed_planning_time=60))
        self.assertEqual(res.error_code, res.NO_PATH_EXISTS, res.message)
        self.assertTrue(res.certified, res.message)
        self.assertIn('different components', res.message)
        self.assertEqual(len(res.trajectory.points), 0)
        # The node still answers the next request.
        res = self.plan(PlanPathRequest(start=js(FREE), goal=js(FREE2), planner=PLANNER, allowed_planning_time=60))
        self.assertEqual(res.error_code, res.SUCCESS, res.message)

    def test_g_markers(self):
        self.build(planner=PLANNER, wait=True, force=False)
        msg = rospy.wait_for_message(NODE + '/roadmap_markers', MarkerArray, timeout=60)
        self.assertEqual(msg.markers[0].action, Marker.DELETEALL)
        seen = set()
        for m in msg.markers[1:]:
            self.assertNotIn((m.ns, m.id), seen)
            seen.add((m.ns, m.id))
            if m.type == Marker.LINE_LIST:
                self.assertEqual(len(m.points) % 2, 0, m.ns)
                self.assertGreater(len(m.points), 0, m.ns)
        namespaces = {m.ns for m in msg.markers[1:]}
        for ns in ('bounds', 'cobstacle', 'silhouette', 'slice', 'critical'):
            self.assertIn(ns, namespaces)
        # The workspace view: each roadmap curve traced by the last link's origin.
        msg = rospy.wait_for_message(NODE + '/workspace_markers', MarkerArray, timeout=60)
        self.assertEqual(msg.markers[0].action, Marker.DELETEALL)
        traces = [m for m in msg.markers[1:] if m.ns in ('silhouette_trace', 'slice_trace')]
        self.assertTrue(traces, [m.ns for m in msg.markers])
        for m in traces:
            self.assertEqual(m.type, Marker.LINE_LIST)
            self.assertGreater(len(m.points), 0, m.ns)
            self.assertEqual(len(m.points) % 2, 0, m.ns)

    def test_f2_cells_planner(self):
        # The cell decomposition answers when a request names it: a certified
        # path that replays free, and a certified NO_PATH_EXISTS that names its
        # certificate (the refined cells that separate start and goal, or the
        # separating slice).
        res = self.plan(PlanPathRequest(start=js(FREE), goal=js(FREE2), planner='cells',
                                        allowed_planning_time=120))
        self.assertEqual(res.error_code, res.SUCCESS, res.message)
        self.assertTrue(res.certified)
        rep = self.check_path(trajectory=res.trajectory)
        self.assertFalse(rep.colliding, rep.message)
        res = self.plan(PlanPathRequest(start=js(FREE), goal=js([-math.pi / 2, 0.0]), planner='cells',
                                        allowed_planning_time=60))
        self.assertEqual(res.error_code, res.NO_PATH_EXISTS, res.message)
        self.assertTrue(res.certified, res.message)
        self.assertTrue('non-blocked cells' in res.message or 'joint1' in res.message, res.message)
        st = self.get_roadmap(planner='cells', include_graph=False)
        self.assertEqual(st.state, 'ready')
        self.assertGreater(st.stats.free_cells, 0)


    def test_h_cache_rebuilds_only_when_the_scene_changes(self):
        first = self.build(planner=PLANNER, wait=True, force=False)
        self.assertEqual(first.error_code, first.SUCCESS, first.message)
        again = self.build(planner=PLANNER, wait=True, force=False)
        self.assertEqual(again.stats.key, first.stats.key)
        self.assertEqual(again.stats.build_time, first.stats.build_time, 'rebuilt without a scene change')
        # A new object (far from the arm) is a new scene: a new key and a build.
        self.objects.publish(box_object('far_box', (5.0, 5.0, 0.15)))
        deadline = time.time() + 10
        changed = self.build(planner=PLANNER, wait=True, force=False)
        while changed.stats.key == first.stats.key and time.time() < deadline:
            time.sleep(0.2)
            changed = self.build(planner=PLANNER, wait=True, force=False)
        self.assertNotEqual(changed.stats.key, first.stats.key)
        # Back to the first scene: the first roadmap again, not a new build.
        self.objects.publish(box_object('far_box', (0, 0, 0), op=CollisionObject.REMOVE))
        deadline = time.time() + 10
        back = self.build(planner=PLANNER, wait=True, force=False)
        while back.stats.key != first.stats.key and time.time() < deadline:
            time.sleep(0.2)
            back = self.build(planner=PLANNER, wait=True, force=False)
        self.assertEqual(back.stats.key, first.stats.key)
        self.assertTrue(back.stats.loaded_from_cache or back.stats.build_time == first.stats.build_time,
                        'the first scene was built again: %s' % back.stats.message)

    def test_i_build_action_feedback_and_cancel(self):
        client = actionlib.SimpleActionClient(NODE + '/build_roadmap_task', BuildRoadmapTaskAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(30)), 'no build_roadmap_task action server')
        # A forced build of the default planner's roadmap: feedback, then success.
        feedback = []
        client.send_goal(BuildRoadmapTaskGoal(planner=PLANNER, force=True),
                         feedback_cb=lambda fb: feedback.append((fb.progress, fb.stage)))
        self.assertTrue(client.wait_for_result(rospy.Duration(120)))
        self.assertEqual(client.get_state(), GoalStatus.SUCCEEDED, client.get_goal_status_text())
        result = client.get_result()
        self.assertEqual(result.error_code, 1, result.message)
        self.assertEqual(result.stats.planner, PLANNER)
        self.assertTrue(result.stats.certified, result.message)
        self.assertFalse(result.stats.loaded_from_cache, 'a forced build loaded the cache')
        self.assertTrue(feedback, 'no feedback')
        self.assertTrue(all(0.0 <= f <= 1.0 for f, _ in feedback), feedback)
        # Cancel: the Voronoi diagram of this scene takes seconds to build; the
        # goal is preempted after its first feedback and the build stops.
        feedback = []
        client.send_goal(BuildRoadmapTaskGoal(planner='voronoi', force=True),
                         feedback_cb=lambda fb: feedback.append((fb.progress, fb.stage)))
        deadline = time.time() + 30
        while not feedback and time.time() < deadline:
            time.sleep(0.05)
        self.assertTrue(feedback, 'no feedback before the cancel')
        client.cancel_goal()
        self.assertTrue(client.wait_for_result(rospy.Duration(60)))
        self.assertEqual(client.get_state(), GoalStatus.PREEMPTED, client.get_goal_status_text())
        self.assertEqual(client.get_result().message, 'cancelled')
        st = self.get_roadmap(planner='voronoi', include_graph=False)
        self.assertNotEqual(st.state, 'ready', 'the cancelled build finished: %s' % st.message)
        self.assertNotEqual(st.state, 'building', 'the cancelled build still runs')
        # The node still answers, from the roadmap.
        res = self.plan_answer(FREE, FREE2)
        self.assertEqual(res.error_code, res.SUCCESS, res.message)

    def test_j_diagnostics(self):
        self.build(planner=PLANNER, wait=True, force=False)
        deadline = time.time() + 30
        status = None
        while status is None and time.time() < deadline:
            msg = rospy.wait_for_message('/diagnostics', DiagnosticArray, timeout=10)
            status = next((s for s in msg.status if 'canny_planner' in s.name and 'roadmap' in s.name), None)
        self.assertIsNotNone(status, 'no roadmap status of canny_planner on /diagnostics')
        values = {kv.key: kv.value for kv in status.values}
        self.assertEqual(values.get('roadmap state'), 'ready', values)
        for key in ('last build time [s]', 'cache hits', 'scene obstacles', 'progress'):
            self.assertIn(key, values)
        self.assertGreaterEqual(float(values['last build time [s]']), 0.0)
        self.assertGreaterEqual(int(values['cache hits']), 0)
        self.assertEqual(int(values['scene obstacles']), 1, values)  # the block of one_box.yaml
        self.assertEqual(status.level, status.OK, status.message)


if __name__ == '__main__':
    rospy.init_node('probe_node_services')
    rostest.rosrun('canny_tests', 'node_services', NodeServices)
