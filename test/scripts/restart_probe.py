#!/usr/bin/env python3
"""Restart safety of canny_planner_node's roadmap cache.

The probe starts the node itself (so that it can SIGKILL it, by pid) on the
2R arm beside one box, with a cache folder of its own, and checks what a
restart finds:
  1. killed during the roadmap build: no cache file; the restart rebuilds;
  2. a restart with the valid file: loaded from the cache, same statistics;
  3. killed during the cache write (blocked inside it: the temporary file it
     opens is a FIFO the probe planted, so the kill lands between open and
     rename): the old valid file is still in place and loads;
  4. a torn or corrupted file at the cache path (half a file, a flipped byte):
     rejected by the checksum and rebuilt, and the rebuilt file is valid.
After every restart the node plans, and the path replays free.
"""
import math
import os
import shutil
import signal
import subprocess
import tempfile
import time
import unittest

import rospy
import rostest
from canny_msgs.srv import BuildRoadmap, CheckPath, GetRoadmap, PlanPath, PlanPathRequest
from sensor_msgs.msg import JointState

NAME = '/canny_restart'
JOINTS = ['joint1', 'joint2']
FREE, FREE2 = [math.pi / 2, 0.0], [2.0, 0.3]
PLANNER = 'roadmap'  # the node's default: the silhouette roadmap


def js(q):
    return JointState(name=list(JOINTS), position=list(q))


class Restart(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.cache = tempfile.mkdtemp(prefix='canny_restart_cache_')
        cls.robots = rospy.get_param('~robots')
        cls.scene = rospy.get_param('~scene')
        cls.proc = None
        cls.log = open(os.path.join(cls.cache, 'node.log'), 'w')

    @classmethod
    def tearDownClass(cls):
        cls.stop_node(signal.SIGTERM)
        cls.log.close()
        shutil.rmtree(cls.cache, ignore_errors=True)

    # ------------------------------------------------------------ node
    @classmethod
    def start_node(cls, build_on_start=True):
        assert cls.proc is None
        cmd = ['rosrun', 'canny_planner', 'canny_planner_node', '__name:=' + NAME.strip('/'),
               '_robot_file:=' + os.path.join(cls.robots, 'planar_2r.urdf'),
               '_scene_file:=' + cls.scene, '_cache_dir:=' + cls.cache,
               '_default_planner:=' + PLANNER, '_build_on_start:=' + ('true' if build_on_start else 'false')]
        # rosrun execs the node: the pid is the node's.
        cls.proc = subprocess.Popen(cmd, stdout=cls.log, stderr=subprocess.STDOUT)
        for s in ('get_roadmap', 'plan_path', 'check_path', 'build_roadmap'):
            rospy.wait_for_service(NAME + '/' + s, timeout=60)
        cls.get = rospy.ServiceProxy(NAME + '/get_roadmap', GetRoadmap)
        cls.plan = rospy.ServiceProxy(NAME + '/plan_path', PlanPath)
        cls.check = rospy.ServiceProxy(NAME + '/check_path', CheckPath)
        cls.build = rospy.ServiceProxy(NAME + '/build_roadmap', BuildRoadmap)

    @classmethod
    def stop_node(cls, sig=signal.SIGKILL):
        if cls.proc is None:
            return
        if cls.proc.poll() is None:
            os.kill(cls.proc.pid, sig)
            try:
                cls.proc.wait(15)
            except subprocess.TimeoutExpired:
                os.kill(cls.proc.pid, signal.SIGKILL)
                cls.proc.wait(15)
        cls.proc = None
        # Let the master drop the old services before the next start registers them.
        deadline = time.time() + 5
        while time.time() < deadline:
            try:
                rospy.wait_for_service(NAME + '/get_roadmap', timeout=0.2)
            except rospy.ROSException:
                break
            try:
                rospy.ServiceProxy(NAME + '/get_roadmap', GetRoadmap)(planner=PLANNER)
            except (rospy.ServiceException, rospy.ROSException):
                break
            time.sleep(0.1)

    def wait_ready(self, timeout=120):
        deadline = time.time() + timeout
        while True:
            st = self.get(planner=PLANNER, include_graph=False)
            if st.state in ('ready', 'failed'):
                return st
            self.assertLess(time.time(), deadline, 'roadmap not ready: %s %s' % (st.state, st.message))
            time.sleep(0.05)

    def cache_files(self):
        return sorted(f for f in os.listdir(self.cache) if f.endswith('.roadmap'))

    def plans_and_replays(self):
        res = self.plan(PlanPathRequest(start=js(FREE), goal=js(FREE2), planner=PLANNER,
                                        allowed_planning_time=60))
        self.assertEqual(res.error_code, res.SUCCESS, res.message)
        rep = self.check(trajectory=res.trajectory)
        self.assertFalse(rep.colliding, rep.message)
        self.assertTrue(rep.certified)

    def stats_of(self, st):
        s = st.stats
        return (s.key, s.nodes, s.edges, s.slices, s.joins, s.components, s.certified)

    # ------------------------------------------------------------ the sequence
    def test_restarts(self):
        # 1. Killed during the build (started by request, so that no start-up
        # race lets it finish first).
        outcomes = []
        self.start_node(build_on_start=False)
        # The roadmap build of this scene takes a fraction of a second: when it
        # finishes before the probe sees it under way, its cache file is
        # removed and the build is forced again (a race of the probe, not of
        # the node).
        # The kill can also land just after the build finished (between the
        # probe's look and the signal): then its file must be whole (written
        # to a temporary file and renamed), and the probe tries again.
        caught = False
        for attempt in range(20):
            res = self.build(planner=PLANNER, wait=False, force=True)
            self.assertEqual(res.error_code, res.SUCCESS, res.message)
            deadline = time.time() + 30
            st = self.get(planner=PLANNER)
            while st.state == 'building' and st.progress <= 0.0:
                self.assertLess(time.time(), deadline)
                time.sleep(0.005)
                st = self.get(planner=PLANNER)
            if st.state == 'building':
                key = st.stats.key
                progress = st.progress
                self.stop_node(signal.SIGKILL)
                files = self.cache_files()
                if not files:
                    caught = True
                    break
                self.assertEqual(files, [key + '.roadmap'], 'a killed build left a cache file')
                with open(os.path.join(self.cache, files[0]), 'rb') as f:
                    self.assertTrue(valid_cache_file(f.read()), 'a killed build left a partial cache file')
                os.remove(os.path.join(self.cache, files[0]))
                self.start_node(build_on_start=False)
                continue
            self.wait_ready()
            for f in self.cache_files():
                os.remove(os.path.join(self.cache, f))
        self.assertTrue(caught, 'the build finished before the probe could kill it, 20 times')
        outcomes.append('killed during the build at %.0f%%: no cache file; restart rebuilt' % (100 * progress))
        self.start_node()
        st = self.wait_ready()
        self.assertEqual(st.state, 'ready', st.message)
        self.assertFalse(st.stats.loaded_from_cache, 'nothing valid was cached, yet it loaded')
        self.assertEqual(st.stats.key, key)
        built = self.stats_of(st)
        self.plans_and_replays()
        path = os.path.join(self.cache, key + '.roadmap')
        self.assertEqual(self.cache_files(), [key + '.roadmap'])
        with open(path, 'rb') as f:
            good = f.read()
        self.assertTrue(valid_cache_file(good))
        self.stop_node(signal.SIGKILL)

        # 2. A restart with the valid file reuses it.
        self.start_node()
        st = self.wait_ready()
        self.assertTrue(st.stats.loaded_from_cache, st.message)
        self.assertEqual(self.stats_of(st), built)
        self.stop_node(signal.SIGKILL)

        # 3. Killed inside the cache write: the temporary file it writes to is
        # a FIFO without a reader, so the writer blocks in it until killed.
        self.start_node(build_on_start=False)
        fifo = path + '.tmp.%d' % self.proc.pid
        os.mkfifo(fifo)
        res = self.build(planner=PLANNER, wait=False, force=True)
        self.assertEqual(res.error_code, res.SUCCESS, res.message)
        deadline = time.time() + 60
        while not self.writer_blocked():
            self.assertLess(time.time(), deadline, 'the node never opened its temporary cache file')
            time.sleep(0.02)
        how = self.blocked_how
        self.stop_node(signal.SIGKILL)
        os.unlink(fifo)
        with open(path, 'rb') as f:
            self.assertEqual(f.read(), good, 'a write killed before its rename changed the cache file')
        self.start_node()
        st = self.wait_ready()
        self.assertTrue(st.stats.loaded_from_cache, st.message)
        self.assertEqual(self.stats_of(st), built)
        self.plans_and_replays()
        self.stop_node(signal.SIGKILL)
        outcomes.append('killed inside the cache write (blocked, seen by %s): old file unchanged; '
                        'restart loaded it' % how)

        # 4. Torn and corrupted files at the cache path are rebuilt, never loaded.
        flipped = bytearray(good)
        flipped[len(good) // 2] ^= 0x04
        for what, data in (('half a file', good[:len(good) // 2]), ('a flipped byte', bytes(flipped)),
                           ('an empty file', b'')):
            with open(path, 'wb') as f:
                f.write(data)
            self.start_node()
            st = self.wait_ready()
            self.assertEqual(st.state, 'ready', '%s: %s' % (what, st.message))
            self.assertFalse(st.stats.loaded_from_cache, '%s was loaded' % what)
            self.assertEqual(self.stats_of(st), built, what)
            self.plans_and_replays()
            self.stop_node(signal.SIGKILL)
            with open(path, 'rb') as f:
                self.assertTrue(valid_cache_file(f.read()), 'the rebuild after %s left no valid file' % what)
            outcomes.append('%s at the cache path: rejected, rebuilt, valid file written' % what)
        self.start_node()
        st = self.wait_ready()
        self.assertTrue(st.stats.loaded_from_cache, 'the rebuilt file was not reused: ' + st.message)
        self.assertEqual(self.stats_of(st), built)
        outcomes.append('restart after the rebuilds: loaded from the cache')
        print('restart outcomes:\n  ' + '\n  '.join(outcomes))
        rospy.loginfo('restart outcomes: %s', outcomes)

    def writer_blocked(self):
        """True when a thread of the node sleeps opening a FIFO (the kernel's
        wait for a reader, as /proc/<pid>/task/*/wchan shows); where wchan is
        hidden: the build has reported its end for a second and the job still
        runs, which only the blocked write explains."""
        task = '/proc/%d/task' % self.proc.pid
        for tid in os.listdir(task):
            try:
                with open(os.path.join(task, tid, 'wchan')) as f:
                    w = f.read()
            except OSError:
                continue
            if 'wait_for_partner' in w or 'fifo' in w:
                self.blocked_how = 'wchan ' + w.strip()
                return True
        st = self.get(planner=PLANNER)
        if st.state != 'building' or st.progress < 1.0:
            return False
        time.sleep(1.0)
        st = self.get(planner=PLANNER)
        self.blocked_how = 'a finished build that stays running'
        return st.state == 'building' and st.progress >= 1.0


def valid_cache_file(data):
    """The outer checksum line of a cache file matches its body (roadmap::fnv1a)."""
    pos = data.rfind(b'checksum ')
    if pos < 0:
        return False
    h = 1469598103934665603  # the offset basis roadmap::fnv1a uses
    for b in data[:pos]:
        h = ((h ^ b) * 0x100000001b3) & 0xffffffffffffffff
    return data[pos + 9:].strip() == b'%016x' % h


if __name__ == '__main__':
    rospy.init_node('restart_probe')
    rostest.rosrun('canny_tests', 'restart', Restart)
