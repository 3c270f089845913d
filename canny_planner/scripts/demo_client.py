#!/usr/bin/env python3
"""The demo client: waits for the planning node, shows roadmap build progress,
asks for a feasible and an infeasible motion, and prints both answers.

Usage: demo_client.py [--feasible-start=Q --feasible-goal=Q]
                      [--infeasible-start=Q --infeasible-goal=Q]
                      [--planner=NAME] [--node=/canny_planner] [--strict]
where Q is comma-separated joint values in the group's order (write
--flag=-1.2,0.3 with '=' so that negative values are not read as flags).
Prints whether each answer is the one the scene implies (a path; a certified
NO_PATH_EXISTS). --planner defaults to '' (the node's default_planner).
Exit status 0 when the node answered every request (with a
path, a certified answer or an honest "not found"), 1 when a service failed
or the node reported an internal error; --strict also requires the expected
answers.
"""
import argparse
import sys
import time

import rospy
from canny_msgs.srv import BuildRoadmap, GetRoadmap, PlanPath, PlanPathRequest, PlanPathResponse
from sensor_msgs.msg import JointState

CODES = {v: k for k, v in vars(PlanPathResponse).items() if isinstance(v, int) and k.isupper()}


def values(text):
    return [float(v) for v in text.split(',')]


def joint_state(names, vals):
    return JointState(name=list(names), position=list(vals))


def show(title, res):
    print('--- %s' % title)
    print('  error_code   : %d (%s)' % (res.error_code, CODES.get(res.error_code, '?')))
    print('  message      : %s' % res.message)
    print('  certified    : %s' % res.certified)
    pts = res.trajectory.points
    if pts:
        print('  waypoints    : %d, duration %.2f s' % (len(pts), pts[-1].time_from_start.to_sec()))
        print('  length       : %.4f   clearance: %.4f' % (res.length, res.clearance))
    print('  planning time: %.3f s (roadmap: %s)' % (res.planning_time, res.roadmap_source or '-'))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--node', default='/canny_planner')
    for kind in ('feasible', 'infeasible'):
        ap.add_argument('--%s-start' % kind)
        ap.add_argument('--%s-goal' % kind)
    ap.add_argument('--planner', default='', help="planner name; '' (the default) is the node's default_planner")
    ap.add_argument('--strict', action='store_true')
    args, _ = ap.parse_known_args(rospy.myargv()[1:])
    args.feasible = (args.feasible_start, args.feasible_goal) if args.feasible_start else None
    args.infeasible = (args.infeasible_start, args.infeasible_goal) if args.infeasible_start else None
    rospy.init_node('canny_demo_client', anonymous=True)
    node = args.node
    for srv in ('plan_path', 'get_roadmap', 'build_roadmap'):
        rospy.wait_for_service(node + '/' + srv, timeout=60)
    get_rm = rospy.ServiceProxy(node + '/get_roadmap', GetRoadmap)
    build = rospy.ServiceProxy(node + '/build_roadmap', BuildRoadmap)
    plan = rospy.ServiceProxy(node + '/plan_path', PlanPath)
    names = rospy.get_param(node + '/group_joints')

    print('canny_planner demo: joints %s' % ', '.join(names))
    build(planner=args.planner, wait=False, force=False)
    # Progress: a line when the state changes, every 5 % and at least every
    # 15 s (a build from scratch of the default scene takes minutes; from the
    # cache, a moment).
    last, last_t, t0 = None, 0.0, time.time()
    deadline = t0 + 1800
    while not rospy.is_shutdown() and time.time() < deadline:
        st = get_rm(planner=args.planner, include_graph=False)
        now = time.time()
        step = (st.state, int(20.0 * st.progress))
        if step != last or now - last_t >= 15.0:
            stage = st.message if st.state == 'building' else ''
            print('  %-7s %-9s %5.1f%%  %5.0f s  %s' % (st.stats.planner or args.planner, st.state,
                                                        100.0 * st.progress, now - t0, stage), flush=True)
            last, last_t = step, now
        if st.state in ('ready', 'failed'):
            break
        time.sleep(0.2)
    s = st.stats
    built = 'loaded from the cache' if s.loaded_from_cache else 'built in %.2f s' % s.build_time
    if s.planner == 'cells':
        print('  cell decomposition: %d free, %d blocked, %d undecided cells, %d components of the '
              'non-blocked cells, %s' % (s.free_cells, s.blocked_cells, s.undecided_cells, s.components, built))
    else:
        print('  roadmap: %d nodes, %d edges, %d components, %d critical points, %d slices, '
              '%s, certified=%s' % (s.nodes, s.edges, s.components, s.critical_points, s.slices, built,
                                    s.certified))
    served = st.state == 'ready'
    ok = served
    if args.feasible:
        req = PlanPathRequest(start=joint_state(names, values(args.feasible[0])),
                              goal=joint_state(names, values(args.feasible[1])),
                              planner=args.planner, allowed_planning_time=30.0)
        res = plan(req)
        show('feasible query %s -> %s' % tuple(args.feasible), res)
        good = res.error_code == res.SUCCESS
        print('  expected a path: %s' % ('yes' if good else 'NO'))
        ok = ok and good
        served = served and 'internal error' not in res.message
    if args.infeasible:
        req = PlanPathRequest(start=joint_state(names, values(args.infeasible[0])),
                              goal=joint_state(names, values(args.infeasible[1])),
                              planner=args.planner, allowed_planning_time=30.0)
        res = plan(req)
        show('infeasible query %s -> %s' % tuple(args.infeasible), res)
        good = res.error_code == res.NO_PATH_EXISTS and res.certified
        print('  expected a certified NO_PATH_EXISTS: %s' % ('yes' if good else 'NO (the answer above says why)'))
        ok = ok and good
        served = served and 'internal error' not in res.message
    if ok:
        print('demo OK: both answers are the expected ones')
    elif served:
        print('demo finished: the node answered every request, not every answer is the expected one')
    else:
        print('demo FAILED: the node did not serve every request')
    return 0 if (ok or (served and not args.strict)) else 1


if __name__ == '__main__':
    sys.exit(main())
