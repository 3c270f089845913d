"""Markdown tables for bench_planners (ours vs OMPL) from its JSON; used by scripts/bench.sh."""

def fmt(v, spec='%.3g'):
    if v is None:
        return '–'
    if isinstance(v, float):
        return spec % v
    return str(v)
def planners_tables(r):
    """Readable tables for bench_planners (ours vs OMPL), from its JSON."""
    out = ['Command `%s`, seed %s, OMPL %s, %s CPUs, %s s in all%s.' % (
        r.get('command'), r.get('seed'), r.get('ompl_version'), r.get('cpus'),
        fmt(r.get('total_seconds'), '%.0f'), ' (quick subset)' if r.get('quick') else ''), '']
    out += ['### Summary: ours / OMPL\'s best', '',
            '| scene | median query time (s) | success within budget | median clearance (m) | '
            'infeasible queries answered NO_PATH_EXISTS (certified) |', '|---|---|---|---|---|']
    def ratio(x):
        if x.get('ours') is None:
            return 'ours: none / %s (%s)' % (fmt(x.get('ompl_best')), x.get('ompl_best_planner') or '–')
        return '%s (%s) / %s (%s) = **%s**' % (fmt(x['ours']), x['ours_planner'], fmt(x.get('ompl_best')),
                                               x.get('ompl_best_planner') or '–', fmt(x.get('ratio')))
    def certified(x):
        if x is None or x.get('ours') is None and x.get('ompl_best') is None:
            return 'no infeasible queries'
        if x.get('ours') is None:
            return 'ours: none'
        # OMPL cannot prove infeasibility: its best is 0 and the ratio undefined.
        return '%s (%s) / %s' % (fmt(x['ours']), x['ours_planner'], fmt(x.get('ompl_best')))
    for s in r.get('summary', []):
        out.append('| %s | %s | %s | %s | %s |' % (s['scene'], ratio(s['query_time_median']), ratio(s['success']),
                                                  ratio(s['clearance_median']), certified(s.get('infeasible_certified'))))
    out.append('')
    for sc in r.get('scenes', []):
        out += ['### %s' % sc['scene'], '',
                '%s. Robot `%s` (%d joint values, %d coordinates), `%s`, %d queries (%d infeasible by design, '
                '%d hard), budget %s s per query, seed %s. Separator check: %s. Label conflicts: %d; feasible '
                'queries no planner solved: %d.' % (
                    sc['description'], sc['robot'], sc['joint_values'], sc['coordinates'], sc['scene_file'],
                    sc['queries'], sc['infeasible_by_design'], sc['hard_queries'], fmt(sc['budget_s']), sc['seed'],
                    ', '.join('%s %s' % (k, v) for k, v in sc['separator_check'].items()),
                    sc['label_conflicts'], sc['feasible_unsolved_by_all']), '',
                '| planner | status | build (s) | query median / p95 (s) | success | infeasible: no-path / timeout / '
                'not found | length | clearance median / min (m) | exact replay: colliding segments / segments '
                '(paths) | peak RSS delta (MB) |',
                '|---|---|---|---|---|---|---|---|---|---|']
        for p in sc['planners']:
            inf = p.get('infeasible_answers', {})
            rp = p.get('replay', {})
            out.append('| %s | %s | %s | %s / %s | %d / %d | %d / %d / %d | %s | %s / %s | %d / %d (%d%s) | %s |' % (
                p['planner'], p['status'], fmt(p['preprocessing_s']), fmt(p['query_s_median']), fmt(p['query_s_p95']),
                p['solved_within_budget'], p['feasible_queries'], inf.get('no_path_exists', 0), inf.get('timeout', 0),
                inf.get('not_found', 0) + inf.get('error', 0), fmt(p['path_length_median']),
                fmt(p['clearance_median']), fmt(p['clearance_min']), rp.get('segments_colliding', 0),
                rp.get('segments', 0), rp.get('paths', 0), ', capped' if rp.get('capped') else '',
                fmt(p['peak_rss_delta_kb'] / 1024.0 if (p.get('peak_rss_delta_kb') or -1) >= 0 else None)))
        notes = ['- %s: %s' % (p['planner'], p['note']) for p in sc['planners'] if p.get('note')]
        out += [''] + (notes + [''] if notes else [])
    for k, v in sorted(r.get('method', {}).items()):
        out.append('- %s: %s' % (k, v))
    out.append('')
    return out


def path_check_table(r):
    """Summary of bench_path_check: time per segment and misses, ours vs FCL (same segments)."""
    out = ['### Summary: exact path checking vs FCL, same robot, scene and segments', '',
           '%s obstacles; FCL discrete checking at %s states per segment (MoveIt\'s default resolution). '
           'Ratios are ours / FCL (mean time per segment; below 1 we are faster).' % (
               r.get('obstacles'), r.get('fcl_discrete_states')), '',
           '| robot | DOF | segments | ours (µs) | FCL discrete (µs) | ours / discrete | FCL CCD (µs) | '
           'ours / CCD | misses: ours / discrete / CCD |', '|---|---|---|---|---|---|---|---|---|']
    for x in r.get('results', []):
        o, d, c = x['ours_algebraic_decide'], x['fcl_discrete_201'], x['fcl_ccd_conservative_advancement']
        out.append('| %s (%s) | %s | %s | %s | %s | **%s** | %s | **%s** | %s / %s / %s |' % (
            x.get('robot'), x.get('segments'), x.get('dof'), x.get('count'), fmt(o['mean_us']), fmt(d['mean_us']),
            fmt(x.get('ratio_ours_decide_over_fcl_discrete')), fmt(c['mean_us']),
            fmt(x.get('ratio_ours_decide_over_fcl_ccd')), o['misses'], d['misses'], c['misses']))
    out.append('')
    return out


def growth_table(g):
    """Build time against the obstacle count, with the fitted exponent."""
    out = ['### Build time growth with the obstacle count', '', g.get('note', ''), '',
           '| obstacles | ' + ' | '.join(str(k) for k in g['obstacles']) + ' | exponent |',
           '|---|' + '---|' * (len(g['obstacles']) + 1)]
    for key, label in (('roadmap_discs', 'silhouette roadmap, square minus discs (s)'),
                       ('roadmap_planar_2r_ring', 'silhouette roadmap, 2R arm among boxes (s)'),
                       ('cells_planar_2r_ring', 'cells, 2R arm among boxes (s)')):
        if key in g:
            out.append('| %s | %s | **%s** |' % (label, ' | '.join(fmt(x['build_s']) for x in g[key]),
                                                 fmt(g.get('exponent_' + key), '%.2f')))
    if 'roadmap_planar_3r_posts' in g:
        rows = g['roadmap_planar_3r_posts']
        out += ['', '| posts | ' + ' | '.join(str(k) for k in g['posts']) + ' | exponent |',
                '|---|' + '---|' * (len(g['posts']) + 1),
                '| silhouette roadmap, 3R arm among posts (s) | %s | **%s** |' % (
                    ' | '.join(fmt(x['build_s']) for x in rows), fmt(g.get('exponent_roadmap_planar_3r_posts'), '%.2f')),
                '| components, certified | %s | |' % ' | '.join(
                    '%s, %s' % (x['components'], 'yes' if x['certified'] else 'no') for x in rows)]
    out.append('')
    return out
