#!/usr/bin/env python3
"""Scores a fixed-lag TC + carrier-phase trajectory (<cfg>_tc.csv of `plnav run`, causal states,
`fixed` column) against the simulated truth.csv (antenna): fix rate from t0 + 30 s, 3D MAE over
the fixed epochs, wrong fixes (labelled fixed and > 0.10 m off), and the re-fix time after each
blocked stretch: from its end (seconds after the first epoch, given by the caller from the
scenario's sky mask; only for scoring) to the first fixed epoch ('inf': none). Prints one line
of key=value; used by bench/tc_phase_fl_seeds.sh.

  tc_phase_fl_eval.py TC_CSV TRUTH_CSV [STRETCH_END_S ...]
  tc_phase_fl_eval.py --summary < CAMPAIGN_OUTPUT   (the lines of bench/tc_phase_fl_seeds.sh:
      per drive the mean fixed share from 30 s (min-max) and from 60 s, the 3D MAE over the
      fixed epochs (mean, median of seeds), wrong epochs (seeds), seeds with a fix, and per
      blocked stretch the seeds re-fixed within 5 s and the median re-fix time)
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


def summary(lines):
    drives = {}
    for line in lines:
        parts = line.split()
        if len(parts) < 4 or '=' not in parts[3]:
            continue
        kv = dict(p.split('=', 1) for p in parts[2:] if '=' in p)
        drives.setdefault(parts[0], []).append(kv)
    for name, runs in drives.items():
        fr = [float(r['fix_rate']) for r in runs]
        fr60 = [float(r['fix_rate_60']) for r in runs]
        mae = sorted(float(r['mae_fixed_m']) for r in runs if r['mae_fixed_m'] != 'nan')
        wrong = [int(r['wrong']) for r in runs]
        out = ('{}: {} seeds, fixed from 30 s {:.1f} % ({:.1f}-{:.1f}), from 60 s {:.1f} %, '
               'MAE fixed {} m (median {}), wrong {} epochs ({} seeds), seeds with a fix {}').format(
            name, len(runs), 100 * sum(fr) / len(fr), 100 * min(fr), 100 * max(fr),
            100 * sum(fr60) / len(fr60),
            '{:.3f}'.format(sum(mae) / len(mae)) if mae else 'nan',
            '{:.3f}'.format(mae[len(mae) // 2]) if mae else 'nan', sum(wrong),
            sum(w > 0 for w in wrong), sum(int(r['fixed_late']) > 0 for r in runs))
        refix = [r['refix_s'].split(',') for r in runs if r.get('refix_s', '-') != '-']
        for i in range(len(refix[0]) if refix else 0):
            t = sorted(float(x[i]) for x in refix)
            out += '; stretch {}: {} of {} re-fixed <= 5 s, median {:.0f} s, {} never'.format(
                i + 1, sum(x <= 5 for x in t), len(t), t[len(t) // 2],
                sum(math.isinf(x) for x in t))
        print(out)


if __name__ == '__main__':
    if len(sys.argv) > 1 and sys.argv[1] == '--summary':
        summary(sys.stdin)
    else:
        main()
