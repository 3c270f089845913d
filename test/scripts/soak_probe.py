#!/usr/bin/env python3
"""Soak probe of canny_planner_node (planar_2r beside one box).

Several client threads send plan, check_state and check_path requests while an
updater moves two boxes between known places with collision_object ADD, MOVE
and REMOVE. The scene is one of 9 known states at every moment; the updater
confirms each update through witness states (the arm pointing at where a box
is, or was), so for every answer the probe knows the few states the node may
have computed it in: those active at some moment between sending the request
and receiving the answer.

Afterwards, with the clients stopped, the probe visits each state and asks
again (cached per state): every answer under load must be the answer of one of
its candidate states, and every returned path must replay free and certified
through ~check_path in that state. The node's resident memory (VmRSS) is
sampled all along; its growth after the warm-up must stay below a bound.

Private parameters: ~duration (s of load), ~clients, ~update_period (s),
~rss_growth_bound_mb, ~report (a JSON file for the figures; empty = none).
"""
import json
import math
import os
import random
import threading
import time
import unittest
import xmlrpc.client

import rosgraph
import rosnode
import rospy
import rostest
from canny_msgs.msg import CollisionObject
from canny_msgs.srv import CheckPath, CheckState, GetRoadmap, PlanPath, PlanPathRequest, PlanPathResponse
from geometry_msgs.msg import Pose
from sensor_msgs.msg import JointState
from shape_msgs.msg import SolidPrimitive
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

NODE = '/canny_planner'
PLANNER = 'roadmap'  # the node's default: the silhouette roadmap
JOINTS = ['joint1', 'joint2']
LIMITS = [(-3.0, 3.0), (-2.9, 2.9)]
VELOCITY = 1.5                       # rad/s, the URDF limit (velocity_scale 1)
RADIUS = 0.7                         # boxes sit on this circle around the base
# Two movable boxes, each absent (None) or at one of two angles; the arm
# pointing at an angle (joint2 = 0) touches only the box placed there.
PLACES = {'soak_a': [None, 1.2, 2.2], 'soak_b': [None, -1.2, -2.2]}
PLAN = PlanPathResponse
CODES = {PLAN.SUCCESS: 'SUCCESS', PLAN.PLANNING_FAILED: 'PLANNING_FAILED',
         PLAN.TIMED_OUT: 'TIMED_OUT', PLAN.START_STATE_IN_COLLISION: 'START_STATE_IN_COLLISION',
         PLAN.GOAL_IN_COLLISION: 'GOAL_IN_COLLISION', PLAN.NO_PATH_EXISTS: 'NO_PATH_EXISTS',
         PLAN.INVALID_ROBOT_STATE: 'INVALID_ROBOT_STATE'}


def js(q):
    return JointState(name=list(JOINTS), position=list(q))


def traj(points):
    t = JointTrajectory(joint_names=JOINTS)
    for i, p in enumerate(points):
        t.points.append(JointTrajectoryPoint(positions=list(p), time_from_start=rospy.Duration(i + 1)))
    return t


def box(oid, angle, op):
    o = CollisionObject()
    o.header.frame_id = 'world'
    o.id = oid
    o.operation = op
    o.pose.orientation.w = 1.0
    if angle is not None:
        o.pose.position.x = RADIUS * math.cos(angle)
        o.pose.position.y = RADIUS * math.sin(angle)
        o.pose.position.z = 0.15
    if op == CollisionObject.ADD:
        o.primitives = [SolidPrimitive(type=SolidPrimitive.BOX, dimensions=[0.15, 0.15, 0.3])]
        p = Pose()
        p.orientation.w = 1.0
        o.primitive_poses = [p]
    return o


def witness(angle):
    return (angle, 0.0)


def node_rss_kb(pid):
    with open('/proc/%d/status' % pid) as f:
        for line in f:
            if line.startswith('VmRSS:'):
                return int(line.split()[1])
    raise RuntimeError('no VmRSS for pid %d' % pid)


def node_pid(name):
    uri = rosnode.get_api_uri(rosgraph.Master('/soak_probe'), name)
    code, _, pid = xmlrpc.client.ServerProxy(uri).getPid('/soak_probe')
    if code != 1:
        raise RuntimeError('getPid failed for ' + name)
    return pid


def retried(proxy, attempts=3):
    """The service proxy `proxy`, asked again when a call loses its connection."""
    def call(*args, **kwargs):
        for k in range(attempts):
            try:
                return proxy(*args, **kwargs)
            except rospy.ServiceException:
                if k + 1 == attempts:
                    raise
                time.sleep(0.05)
    return call


class Soak(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        for s in ('check_state', 'check_path', 'plan_path', 'get_roadmap'):
            rospy.wait_for_service(NODE + '/' + s, timeout=60)
        cls.duration = float(rospy.get_param('~duration', 45.0))
        cls.clients = int(rospy.get_param('~clients', 4))
        cls.update_period = float(rospy.get_param('~update_period', 0.5))
        cls.rss_bound_mb = float(rospy.get_param('~rss_growth_bound_mb', 16.0))
        cls.report = rospy.get_param('~report', '')
        cls.pub = rospy.Publisher('/collision_object', CollisionObject, queue_size=20)
        deadline = time.time() + 10
        while cls.pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.05)
        cls.pid = node_pid(NODE)
        rng = random.Random(20240611)
        cls.configs = [tuple(rng.uniform(lo, hi) for lo, hi in LIMITS) for _ in range(24)]
        cls.pairs = [(rng.randrange(24), rng.randrange(24)) for _ in range(16)]
        cls.paths = [tuple(rng.randrange(24) for _ in range(3)) for _ in range(12)]

    # ------------------------------------------------------------ scene
    def proxies(self):
        return (rospy.ServiceProxy(NODE + '/check_state', CheckState),
                rospy.ServiceProxy(NODE + '/check_path', CheckPath),
                rospy.ServiceProxy(NODE + '/plan_path', PlanPath))

    def move_to(self, state, check_state):
        """Publishes the updates from self.state to `state` one object at a time,
        each confirmed through the witnesses; appends to the timeline."""
        for i, oid in enumerate(sorted(PLACES)):
            old, new = self.state[i], state[i]
            if old == new:
                continue
            if old is None:
                msg = box(oid, new, CollisionObject.ADD)
            elif new is None:
                msg = box(oid, None, CollisionObject.REMOVE)
            else:
                msg = box(oid, new, CollisionObject.MOVE)
            nxt = tuple(new if k == i else v for k, v in enumerate(self.state))
            t_pub = time.time()
            self.pub.publish(msg)
            self.updates[msg.operation] += 1
            deadline = t_pub + 20.0
            while True:
                ok = True
                if new is not None:
                    ok = not check_state(state=js(witness(new))).free
                if ok and old is not None:
                    ok = check_state(state=js(witness(old))).free
                if ok:
                    break
                self.assertLess(time.time(), deadline, 'update %s of %s not applied' % (nxt, oid))
                time.sleep(0.01)
            t_conf = time.time()
            # The previous state may be seen until this update is confirmed.
            self.timeline[-1][2] = t_conf
            self.timeline.append([nxt, t_pub, float('inf')])
            self.state = nxt

    def candidates(self, ts, tr):
        return {s for s, a, b in self.timeline if a <= tr and b >= ts}

    # ------------------------------------------------------------ load
    def client(self, seed, stop, records):
        rng = random.Random(seed)
        check_state, check_path, plan = self.proxies()
        while not stop.is_set():
            kind = rng.random()
            ts = time.time()
            try:
                rec = self.one_request(kind, rng, check_state, check_path, plan)
            except rospy.ServiceException as e:
                self.transport_errors.append((ts - self.t_load, time.time() - self.t_load, str(e)))
                continue
            rec['ts'], rec['tr'] = ts, time.time()
            records.append(rec)

    def one_request(self, kind, rng, check_state, check_path, plan):
        """One random request of a client: a plan, a state check or a path check."""
        if kind < 0.5:
            pair = rng.randrange(len(self.pairs))
            s, g = self.pairs[pair]
            res = plan(PlanPathRequest(start=js(self.configs[s]), goal=js(self.configs[g]),
                                       planner=PLANNER, allowed_planning_time=3.0))
            rec = {'kind': 'plan', 'item': pair, 'code': res.error_code, 'msg': res.message,
                   'certified': res.certified}
            if res.error_code == res.SUCCESS:
                rec['points'] = tuple(tuple(p.positions) for p in res.trajectory.points)
                rec['times'] = [p.time_from_start.to_sec() for p in res.trajectory.points]
        elif kind < 0.8:
            item = rng.randrange(len(self.configs))
            res = check_state(state=js(self.configs[item]))
            rec = {'kind': 'state', 'item': item, 'code': res.error_code, 'free': res.free}
        else:
            item = rng.randrange(len(self.paths))
            res = check_path(trajectory=traj([self.configs[k] for k in self.paths[item]]))
            rec = {'kind': 'path', 'item': item, 'code': res.error_code, 'colliding': res.colliding}
        return rec

    def sample_rss(self, stop, samples):
        t0 = time.time()
        while not stop.is_set():
            samples.append((time.time() - t0, node_rss_kb(self.pid)))
            stop.wait(1.0)

    # ------------------------------------------------------------ checks
    def check_trajectory_shape(self, rec):
        pairs = self.pairs[rec['item']]
        pts, times = rec['points'], rec['times']
        self.assertGreaterEqual(len(pts), 2)
        for end, idx in ((pts[0], pairs[0]), (pts[-1], pairs[1])):
            for a, b in zip(end, self.configs[idx]):
                self.assertAlmostEqual(a, b, places=9)
        self.assertTrue(all(b > a for a, b in zip(times, times[1:])), times)
        for a, b, ta, tb in zip(pts, pts[1:], times, times[1:]):
            for j in range(2):
                self.assertLessEqual(abs(b[j] - a[j]) / (tb - ta), VELOCITY * (1 + 1e-6))

    def test_soak(self):
        # The probe's own calls (updates, ground truth) ask again after a lost
        # connection (see transport_errors below); the load's clients count it.
        check_state, check_path, plan = (retried(p) for p in self.proxies())
        self.state = (None, None)
        self.timeline = [[self.state, 0.0, float('inf')]]
        self.updates = {CollisionObject.ADD: 0, CollisionObject.MOVE: 0, CollisionObject.REMOVE: 0}
        self.assertTrue(check_state(state=js(witness(1.2))).free, 'the scene starts without soak boxes')
        rss0 = node_rss_kb(self.pid)
        stop = threading.Event()
        records, samples = [], []
        self.transport_errors, self.t_load = [], time.time()
        threads = [threading.Thread(target=self.client, args=(k, stop, records)) for k in range(self.clients)]
        threads.append(threading.Thread(target=self.sample_rss, args=(stop, samples)))
        for t in threads:
            t.start()
        rng = random.Random(7)
        t0 = time.time()
        try:
            while time.time() - t0 < self.duration:
                i = rng.randrange(2)
                choices = [p for p in PLACES[sorted(PLACES)[i]] if p != self.state[i]]
                nxt = list(self.state)
                nxt[i] = rng.choice(choices)
                self.move_to(tuple(nxt), check_state)
                time.sleep(self.update_period)
        finally:
            stop.set()
            for t in threads:
                t.join(60)
        load_s = time.time() - t0
        self.assertTrue(os.path.exists('/proc/%d' % self.pid), 'the node died under load')
        self.assertEqual(node_pid(NODE), self.pid, 'the node was restarted')

        # Ground truth per state, asked with no other load (cached per state).
        truth_state, truth_path, truth_plan, replay = {}, {}, {}, {}
        needed = {}
        for r in records:
            r['cands'] = self.candidates(r['ts'], r['tr'])
            for s in r['cands']:
                needed.setdefault(s, []).append(r)
        getr = retried(rospy.ServiceProxy(NODE + '/get_roadmap', GetRoadmap))
        for s in sorted(needed, key=str):
            self.move_to(s, check_state)
            # The structure of this state first, so that no plan times out.
            res = plan(PlanPathRequest(start=js(self.configs[0]), goal=js(self.configs[0]),
                                       planner=PLANNER, allowed_planning_time=120.0))
            self.assertNotEqual(res.error_code, res.TIMED_OUT)
            self.assertEqual(getr(planner=PLANNER).state, 'ready')

            def state_free(k):
                if (s, k) not in truth_state:
                    truth_state[(s, k)] = check_state(state=js(self.configs[k])).free
                return truth_state[(s, k)]
            for r in needed[s]:
                if r['kind'] == 'state':
                    state_free(r['item'])
                elif r['kind'] == 'path' and (s, r['item']) not in truth_path:
                    rep = check_path(trajectory=traj([self.configs[k] for k in self.paths[r['item']]]))
                    truth_path[(s, r['item'])] = rep.colliding
                elif r['kind'] == 'plan':
                    a, b = self.pairs[r['item']]
                    state_free(a), state_free(b)
                    if (s, r['item']) not in truth_plan:
                        res = plan(PlanPathRequest(start=js(self.configs[a]), goal=js(self.configs[b]),
                                                   planner=PLANNER, allowed_planning_time=60.0))
                        truth_plan[(s, r['item'])] = res.error_code
                    if r['code'] == PLAN.SUCCESS and (s, r['points']) not in replay:
                        rep = check_path(trajectory=traj(r['points']))
                        replay[(s, r['points'])] = (rep.colliding, rep.certified)

        def consistent(r, s):
            if r['kind'] == 'state':
                return r['free'] == truth_state[(s, r['item'])]
            if r['kind'] == 'path':
                return r['colliding'] == truth_path[(s, r['item'])]
            a, b = self.pairs[r['item']]
            code = r['code']
            if code == PLAN.SUCCESS:
                return replay[(s, r['points'])] == (False, True) and truth_plan[(s, r['item'])] == code
            if code == PLAN.START_STATE_IN_COLLISION:
                return not truth_state[(s, a)]
            if code == PLAN.GOAL_IN_COLLISION:
                return truth_state[(s, a)] and not truth_state[(s, b)]
            if code == PLAN.TIMED_OUT:     # a budget answer: the build of that scene was running
                return truth_state[(s, a)] and truth_state[(s, b)]
            if code == PLAN.PLANNING_FAILED and 'was cancelled' in r['msg']:
                # the build of that scene was replaced by a newer scene's
                return truth_state[(s, a)] and truth_state[(s, b)]
            return truth_plan[(s, r['item'])] == code

        counts, bad = {}, []
        for r in records:
            self.assertIn(r['code'], CODES if r['kind'] == 'plan' else (1,), r)
            key = r['kind'] + ('/' + CODES[r['code']] if r['kind'] == 'plan' else '')
            counts[key] = counts.get(key, 0) + 1
            if r['kind'] == 'plan' and r['code'] == PLAN.SUCCESS:
                self.assertTrue(r['certified'])
                self.check_trajectory_shape(r)
            if not any(consistent(r, s) for s in r['cands']):
                bad.append(r)
        replays_free = sum(1 for r in records if r['kind'] == 'plan' and r['code'] == PLAN.SUCCESS)

        warm = [kb for t, kb in samples if t >= load_s / 3]
        base = warm[0] if warm else rss0
        growth_mb = (max(warm) - base) / 1024.0 if warm else 0.0
        figures = {
            'load_seconds': round(load_s, 1), 'clients': self.clients, 'requests': len(records),
            'answers': counts, 'paths_replayed_free': replays_free,
            'scene_updates': {'ADD': self.updates[CollisionObject.ADD],
                              'MOVE': self.updates[CollisionObject.MOVE],
                              'REMOVE': self.updates[CollisionObject.REMOVE]},
            'scene_states_visited': len({tuple(s) for s, _, _ in self.timeline}),
            'rss_start_mb': round(rss0 / 1024.0, 1),
            'rss_after_warmup_mb': round(base / 1024.0, 1),
            'rss_max_mb': round(max(kb for _, kb in samples) / 1024.0, 1) if samples else None,
            'rss_growth_after_warmup_mb': round(growth_mb, 1),
            'rss_growth_bound_mb': self.rss_bound_mb,
            'inconsistent_answers': len(bad),
            'transport_errors': len(self.transport_errors),
            'first_transport_errors': [(round(a, 2), round(b, 2), m[-80:]) for a, b, m in self.transport_errors[:5]],
            'verification_calls': len(truth_state) + len(truth_path) + len(truth_plan) + len(replay),
        }
        rospy.loginfo('soak figures: %s', json.dumps(figures, sort_keys=True))
        print('soak figures: ' + json.dumps(figures, sort_keys=True))
        if self.report:
            with open(self.report, 'w') as f:
                json.dump(figures, f, indent=1, sort_keys=True)
        self.assertFalse(bad, 'answers consistent with no candidate scene: %s' % [
            {k: v for k, v in r.items() if k not in ('points', 'times')} for r in bad[:5]])
        self.assertGreater(len(records), 200 * self.duration / 45.0, 'too few requests were served')
        # roscpp now and then closes a non-persistent service connection on the
        # client's hang-up before it writes the reply (ros_comm issue 1976): the
        # client sees "unable to receive data from sender" and asks again. A
        # few in ten thousand; more would be the node's own failure.
        self.assertLess(len(self.transport_errors), 0.002 * max(1, len(records)) + 2,
                        'service calls lost: %s' % self.transport_errors[:5])
        self.assertGreater(sum(self.updates.values()), self.duration / (self.update_period + 1.0) / 2)
        self.assertGreater(counts.get('plan/SUCCESS', 0), 0, counts)
        self.assertLess(growth_mb, self.rss_bound_mb, 'resident memory grew by %.1f MB' % growth_mb)


if __name__ == '__main__':
    rospy.init_node('soak_probe')
    rostest.rosrun('canny_tests', 'soak', Soak)
