#!/usr/bin/env python3
"""rostest probe: rviz runs headless with canny_rviz's demo configuration.

Starts its own Xvfb (a free display, chosen by Xvfb itself through
-displayfd) and rviz with the demo configuration, then checks that
- the planner panel plugin loads (no pluginlib load failure in rviz's output,
  and the panel's own "planner panel ready" line, which needs the URDF and
  the node's group_joints),
- the node publishes the roadmap markers, and a screenshot of the 3D view
  shows them: enough pixels of the silhouette, slice and linking colours
  (with ~planner:=cells, of the free-cell colour instead),
- after a plan_path call (start and goal from ~start / ~goal), the planned
  path's colour appears in the view too.
Exactly the Xvfb and rviz processes it started are stopped afterwards (by
pid, also on failure). The last screenshot is kept (path printed); with
CANNY_RVIZ_SHOT=file.png it is also copied there (docs/images/rviz_demo.png).
"""
import atexit
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rosgraph
import rospy
import rostest
from canny_msgs.srv import PlanPath, PlanPathRequest
from sensor_msgs.msg import JointState

# Marker colours of the contract (0-255), as rviz draws them (markers are unlit).
ROADMAP_COLOURS = {
    'silhouette': (26, 115, 255),
    'slice': (38, 204, 64),
    'link': (255, 153, 0),
}
CELL_COLOURS = {'free_cells': (0, 204, 204)}
PATH_COLOURS = {'path': (255, 0, 255)}
MIN_PATH_PIXELS = 60
TOLERANCE = 14          # per channel
MIN_PIXELS = 150        # roadmap pixels in the 3D view, all three colours together
SCREEN = (1400, 900)
# The 3D view of demo.rviz's window layout (left dock up to x ~ 380, toolbar above y ~ 62).
VIEW = (390, 64, 1000, 800)  # x, y, w, h
PLUGIN_FAILURES = ('failed to load', 'PluginlibFactory', 'canny_rviz: planner panel:')


STARTED = []  # (process, name) of everything this probe started


def stop_all():
    for proc, name in reversed(STARTED):
        stop(proc, name)


def stop(proc, name):
    """Stops one process we started: SIGTERM, then SIGKILL after 10 s."""
    if proc is None or proc.poll() is not None:
        return
    proc.terminate()
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait(timeout=10)
    rospy.loginfo('probe_rviz: stopped %s (pid %d)', name, proc.pid)


def count_colours(png, box, colours):
    """Pixels of each of colours ({name: rgb}) inside box (x, y, w, h) of the PNG."""
    x, y, w, h = box
    raw = subprocess.run(['convert', png, '-crop', '%dx%d+%d+%d' % (w, h, x, y), '+repage',
                          '-depth', '8', 'rgb:-'], check=True, stdout=subprocess.PIPE).stdout
    counts = {k: 0 for k in colours}
    # Count distinct pixel values first: the view is mostly background.
    hist = {}
    for i in range(0, len(raw) - 2, 3):
        key = raw[i:i + 3]
        hist[key] = hist.get(key, 0) + 1
    for key, n in hist.items():
        r, g, b = key[0], key[1], key[2]
        for name, (cr, cg, cb) in colours.items():
            if abs(r - cr) <= TOLERANCE and abs(g - cg) <= TOLERANCE and abs(b - cb) <= TOLERANCE:
                counts[name] += n
    return counts


class RvizHeadless(unittest.TestCase):
    def setUp(self):
        self.xvfb = self.rviz = None
        self.dir = tempfile.mkdtemp(prefix='canny_rviz_probe_')
        self.shot = os.path.join(self.dir, 'rviz.png')
        self.log_path = os.path.join(self.dir, 'rviz.log')

    def tearDown(self):
        stop(self.rviz, 'rviz')
        stop(self.xvfb, 'Xvfb')
        rospy.loginfo('probe_rviz: files in %s', self.dir)

    def start_xvfb(self):
        read_fd, write_fd = os.pipe()
        self.xvfb = subprocess.Popen(
            ['Xvfb', '-displayfd', str(write_fd), '-screen', '0', '%dx%dx24' % SCREEN, '-nolisten', 'tcp'],
            pass_fds=(write_fd,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        STARTED.append((self.xvfb, 'Xvfb'))
        os.close(write_fd)
        number = b''
        deadline = time.time() + 30
        while not number.endswith(b'\n') and time.time() < deadline:
            chunk = os.read(read_fd, 16)
            if not chunk:
                break
            number += chunk
        os.close(read_fd)
        self.assertTrue(number.strip(), 'Xvfb did not report a display')
        return ':' + number.decode().strip()

    def rviz_output(self):
        with open(self.log_path, errors='replace') as f:
            return f.read()

    def roadmap_published_by_node(self):
        master = rosgraph.Master('/probe_rviz')
        publishers, _, _ = master.getSystemState()
        for topic, nodes in publishers:
            if topic == '/canny_planner/roadmap_markers':
                return '/canny_planner' in nodes
        return False

    def screenshot(self, display, colours):
        subprocess.run(['import', '-display', display, '-window', 'root', self.shot], check=True)
        return count_colours(self.shot, VIEW, colours)

    def test_rviz_shows_roadmap_and_loads_panel(self):
        config = rospy.get_param('~config')
        colours = CELL_COLOURS if rospy.get_param('~planner', 'roadmap') == 'cells' else ROADMAP_COLOURS
        display = self.start_xvfb()
        env = dict(os.environ, DISPLAY=display)
        log = open(self.log_path, 'w')
        self.rviz = subprocess.Popen(['stdbuf', '-oL', '-eL', 'rviz', '-d', config], env=env, stdout=log, stderr=subprocess.STDOUT)
        STARTED.append((self.rviz, 'rviz'))

        # The node builds (or loads from its cache) the roadmap first: minutes when cold.
        deadline = time.time() + float(os.environ.get('CANNY_RVIZ_PROBE_WAIT', '600'))
        counts, ready, published = None, False, False
        while time.time() < deadline:
            time.sleep(3)
            self.assertIsNone(self.rviz.poll(), 'rviz exited early:\n' + self.rviz_output()[-3000:])
            out = self.rviz_output()
            for bad in PLUGIN_FAILURES:
                self.assertNotIn(bad, out, 'plugin problem in rviz output:\n' + out[-3000:])
            ready = ready or 'canny_rviz: planner panel ready' in out
            published = published or self.roadmap_published_by_node()
            if not published:
                continue
            counts = self.screenshot(display, colours)
            if ready and sum(counts.values()) >= MIN_PIXELS:
                break
        rospy.loginfo('probe_rviz: screenshot %s, roadmap pixels %s', self.shot, counts)
        self.assertTrue(ready, 'the planner panel never reported ready:\n' + self.rviz_output()[-3000:])
        self.assertTrue(published, '/canny_planner does not publish /canny_planner/roadmap_markers')
        self.assertIsNotNone(counts)
        self.assertGreaterEqual(sum(counts.values()), MIN_PIXELS,
                                'too few roadmap pixels in the 3D view: %s (screenshot %s)' % (counts, self.shot))

        # A planned path on that roadmap is drawn too (C-space view and workspace trace).
        start, goal = rospy.get_param('~start', None), rospy.get_param('~goal', None)
        if start is not None and goal is not None:
            rospy.wait_for_service('/canny_planner/plan_path', timeout=60)
            plan = rospy.ServiceProxy('/canny_planner/plan_path', PlanPath)
            names = rospy.get_param('/canny_planner/group_joints')
            state = lambda values: JointState(name=list(names), position=[float(v) for v in values])
            res = plan(PlanPathRequest(start=state(start), goal=state(goal)))
            self.assertEqual(res.error_code, 1, res.message)
            path = None
            for _ in range(20):
                time.sleep(1.5)
                path = self.screenshot(display, PATH_COLOURS)
                if path['path'] >= MIN_PATH_PIXELS:
                    break
            rospy.loginfo('probe_rviz: path pixels %s (%s)', path, res.message)
            self.assertGreaterEqual(path['path'], MIN_PATH_PIXELS, 'planned path not visible: %s' % path)
        if os.environ.get('CANNY_RVIZ_SHOT') and os.path.exists(self.shot):
            shutil.copyfile(self.shot, os.environ['CANNY_RVIZ_SHOT'])


def on_term(signum, frame):
    # rostest's time limit ends the probe with a signal: leave through tearDown.
    raise SystemExit(1)


if __name__ == '__main__':
    signal.signal(signal.SIGTERM, on_term)
    signal.signal(signal.SIGINT, on_term)
    atexit.register(stop_all)
    rospy.init_node('probe_rviz')
    rostest.rosrun('canny_tests', 'rviz_headless', RvizHeadless, sys.argv)
