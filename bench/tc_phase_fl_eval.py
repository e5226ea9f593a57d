#!/usr/bin/env python3
"""Scores a fixed-lag TC + carrier-phase trajectory (<cfg>_tc.csv of `plnav run`, causal states,
`fixed` column) against the simulated truth.csv (antenna): fix rate from t0 + 30 s, 3D MAE over
the fixed epochs, wrong fixes (labelled fixed and > 0.10 m off), and the re-fix time after each
blocked stretch: from its end (seconds after the first epoch, given by the caller from the
scenario's sky mask; only for scoring) to the first fixed epoch ('inf': none). Prints one line
of key=value; used by bench/tc_phase_fl_seeds.sh.

  tc_phase_fl_eval.py TC_CSV TRUTH_CSV [STRETCH_END_S ...]
"""
import csv
import math
import sys


def rows(path):
    with open(path) as f:
        lines = [l for l in f if not l.startswith('#')]
    return list(csv.DictReader(lines))


def main():
    tc, truth = rows(sys.argv[1]), rows(sys.argv[2])
    ant = {}
    for r in truth:
        t = round(float(r['gps_week']) * 604800 + float(r['gps_tow_s']), 3)
        ant[t] = (float(r['ant_x_m']), float(r['ant_y_m']), float(r['ant_z_m']))
    pts = []
    for r in tc:
        t = round(float(r['gps_week']) * 604800 + float(r['gps_tow_s']), 3)
        if t not in ant:
            continue
        p = (float(r['x_m']), float(r['y_m']), float(r['z_m']))
        err = math.dist(p, ant[t])
        fixed = r.get('fixed', '') == '1'
        sig = int(r['signals_used'] or 0)
        pts.append((t, err, fixed, sig))
    if not pts:
        print('no_points=1')
        return
    t0 = pts[0][0]
    late = [p for p in pts if p[0] >= t0 + 30.0]
    late60 = [p for p in pts if p[0] >= t0 + 60.0]
    fixed = [p for p in late if p[2]]
    wrong = [p for p in pts if p[2] and p[1] > 0.10]
    mae = sum(p[1] for p in fixed) / len(fixed) if fixed else float('nan')
    refix = []
    for end_s in (float(x) for x in sys.argv[3:]):
        after = [p[0] for p in pts if p[0] >= t0 + end_s - 1e-6 and p[2]]
        refix.append(after[0] - (t0 + end_s) if after else float('inf'))
    print('fix_rate_60={:.3f} '.format(sum(p[2] for p in late60) / max(1, len(late60))), end='')
    print('epochs={} late={} fixed_late={} fix_rate={:.3f} mae_fixed_m={:.4f} wrong={} '
          'max_fixed_err_m={:.4f} refix_s={}'.format(
              len(pts), len(late), len(fixed), len(fixed) / max(1, len(late)), mae, len(wrong),
              max((p[1] for p in pts if p[2]), default=float('nan')),
              ','.join('{:.0f}'.format(x) for x in refix) or '-'))


if __name__ == '__main__':
    main()
