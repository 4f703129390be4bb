#!/usr/bin/python3
"""Summary of an OMPL benchmark database written by ompl_benchmark_statistics from the logs of
continuum-bench-ompl: per problem and planner, the success rate (exact solution: solved, not
approximate, tip within tolerance, path valid), planning time and time-metric cost (median and
interquartile range over the successful runs), then the two target checks of issue 5."""
import sqlite3
import statistics
import sys


def quartiles(values):
    if not values:
        return None
    values = sorted(values)
    if len(values) == 1:
        return values[0], values[0], values[0]
    q = statistics.quantiles(values, n=4, method='inclusive')
    return q[0], statistics.median(values), q[2]


def fmt(q, digits=3):
    if q is None:
        return '-'
    return f'{q[1]:.{digits}f} [{q[0]:.{digits}f}, {q[2]:.{digits}f}]'


def main(path):
    db = sqlite3.connect(path)
    columns = {row[1] for row in db.execute('PRAGMA table_info(runs)')}
    for needed in ('tip_error', 'time_metric_cost', 'exact_tip'):
        if needed not in columns:
            sys.exit(f'{path}: column {needed} missing (not a continuum-bench-ompl database?)')
    rows = db.execute('''
        SELECT experiments.name, plannerConfigs.name, runs.exact_tip, runs.correct_solution,
               runs.time, runs.time_metric_cost, runs.tip_error, runs.time_metric_cost_simplified
        FROM runs JOIN experiments ON runs.experimentid = experiments.id
                  JOIN plannerConfigs ON runs.plannerid = plannerConfigs.id
        ORDER BY experiments.id, plannerConfigs.id''').fetchall()
    table = {}
    order = []
    for experiment, planner, exact, correct, time, cost, tip, simplified in rows:
        planner = planner.replace('geometric_', '')
        key = (experiment, planner)
        if key not in table:
            table[key] = {'runs': 0, 'ok': 0, 'time': [], 'cost': [], 'simplified': []}
            order.append(key)
        entry = table[key]
        entry['runs'] += 1
        entry['time'].append(time)
        if exact == 1 and correct == 1:
            entry['ok'] += 1
            entry['cost'].append(cost)
            entry['simplified'].append(simplified)
    header = f'{"problem":<18} {"planner":<17} {"success":>8}  {"planning time [s] median [IQR]":<32} {"time-metric cost [s] median [IQR]":<34} {"after OMPL simplification [s]":<30}'
    print(header)
    print('-' * len(header))
    for key in order:
        e = table[key]
        print(f'{key[0]:<18} {key[1]:<17} {e["ok"]:>3}/{e["runs"]:<4}  {fmt(quartiles(e["time"])):<32} '
              f'{fmt(quartiles(e["cost"]), 2):<34} {fmt(quartiles(e["simplified"]), 2):<30}')
    # Overall per planner.
    print()
    planners = []
    for _, p in order:
        if p not in planners:
            planners.append(p)
    print(f'{"all problems":<18} {"planner":<17} {"success":>8}  {"planning time [s]":<32} {"time-metric cost [s]":<34}')
    for p in planners:
        runs = sum(table[k]['runs'] for k in order if k[1] == p)
        ok = sum(table[k]['ok'] for k in order if k[1] == p)
        times = [t for k in order if k[1] == p for t in table[k]['time']]
        costs = [c for k in order if k[1] == p for c in table[k]['cost']]
        simplified = [c for k in order if k[1] == p for c in table[k]['simplified']]
        print(f'{"":<18} {p:<17} {ok:>3}/{runs:<4}  {fmt(quartiles(times)):<32} {fmt(quartiles(costs), 2):<34} '
              f'{fmt(quartiles(simplified), 2):<30}')
    # The targets: CubeIKSequential succeeds in every run; its median cost <= half RRTConnect's.
    print()
    experiments = []
    for e, _ in order:
        if e not in experiments:
            experiments.append(e)
    for e in experiments:
        seq = table.get((e, 'CubeIKSequential'))
        rrtc = table.get((e, 'RRTConnect'))
        if seq is None:
            continue
        line = f'{e}: CubeIKSequential {seq["ok"]}/{seq["runs"]} successful'
        if rrtc is not None and seq['cost'] and rrtc['cost']:
            ratio = statistics.median(seq['cost']) / statistics.median(rrtc['cost'])
            line += f'; median cost / RRTConnect median cost = {ratio:.2f} ' + \
                    ('(<= 0.5: target met)' if ratio <= 0.5 else '(> 0.5: target NOT met)')
            ratio_s = statistics.median(seq['simplified']) / statistics.median(rrtc['cost'])
            line += f'; after OMPL simplification of both: {ratio_s:.2f}'
        print(line)


if __name__ == '__main__':
    if len(sys.argv) != 2:
        sys.exit('usage: ompl_benchmark_summary.py BENCHMARK.db')
    main(sys.argv[1])
