#!/usr/bin/env python3
"""Scores the TC + carrier-phase batch (`plnav run`, fgo.tight.carrier_phase) against the
simulator's truth.csv (antenna, ECEF) for bench/tc_phase_seeds.sh. One line per configuration
and seed with --run, the campaign table with --table.

Per run, inside the experiment's evaluation window (from evaluation.start_s, 30 s: issue 22's
"after the first 30 s"): the share of epochs labelled fixed (`fixed` column of <cfg>_tc.csv),
the 3D error over them, wrong fixes (an epoch labelled fixed more than 0.10 m off: issue 22),
and the re-fix times: for each blocked stretch (a run of epochs with fewer than 4 signals at the
configuration's signals with L1 phase in the rover RINEX, without the half-cycle flag, which the
TC drops: the GPS satellites, at most ls.max_gps of them as the LS path takes them, plus the
configuration's PLs), the time from the first epoch
with 4 or more again to the first epoch labelled fixed (inf: none before the next stretch or the
end).
"""
import csv
import json
import math
import statistics
import sys

WRONG_FIX_M = 0.10  # issue 22's definition of a wrong fix
MIN_SIGNALS = 4  # issue 22: "within 5 s of 4 signals returning"


def tcs_window(experiment_yaml):
    start, duration = 0.0, math.inf
    for line in open(experiment_yaml):
        s = line.strip()
        if s.startswith('start_s:'):
            start = float(s.split(':')[1])
        elif s.startswith('duration_s:'):
            duration = float(s.split(':')[1])
    return start, duration


def tcs_experiment(experiment_yaml, cfg):
    """(max_gps, the PL ids of configuration cfg) of an experiment written by plnav simulate."""
    max_gps, pls = 0, []
    for line in open(experiment_yaml):
        s = line.strip()
        if s.startswith('max_gps:'):
            max_gps = int(s.split(':')[1])
        elif s.startswith('- {name: ' + cfg + ','):
            pls = [p.strip() for p in s.split('pls: [')[1].split(']')[0].split(',') if p.strip()]
    return max_gps, pls


def tcs_pl_sats(pl_yaml):
    """PL id -> its RINEX satellite (E51)."""
    out, pid = {}, None
    for line in open(pl_yaml):
        s = line.strip()
        if s.startswith('- id:'):
            pid = s.split(':')[1].strip()
        elif s.startswith('sat:') and pid:
            out[pid] = s.split(':')[1].strip()
    return out


def tcs_signal_counts(rover_obs, max_gps, pl_sats):
    """GPS tow -> the configuration's signals with L1C phase and no half-cycle flag (GPS capped
    at max_gps)."""
    counts, gps, pls, tow, types, header = {}, {}, {}, None, {}, True
    for line in open(rover_obs):
        if header:
            if 'SYS / # / OBS TYPES' in line:
                types[line[0]] = line[7:58].split()
            header = 'END OF HEADER' not in line
            continue
        if line.startswith('>'):
            f = line[1:].split()
            tow = round(6 * 86400 + int(f[3]) * 3600 + int(f[4]) * 60 + float(f[5]), 3)
            gps[tow], pls[tow] = 0, 0  # 2022-01-01 (both examples) is a Saturday
            continue
        sat = line[:3]
        if sat[0] not in types or 'L1C' not in types[sat[0]]:
            continue
        k = types[sat[0]].index('L1C')
        field = line[3 + 16 * k:3 + 16 * k + 16]
        lli = field[14:15].strip()
        if not field[:14].strip() or (lli and int(lli) & 2):
            continue  # no phase, or the half-cycle flag: the TC drops that row
        if sat[0] == 'G':
            gps[tow] += 1
        elif sat in pl_sats:
            pls[tow] += 1
    for t in gps:
        counts[t] = (min(gps[t], max_gps) if max_gps > 0 else gps[t]) + pls[t]
    return counts


def tcs_truth(path):
    t = {}
    for r in csv.DictReader(open(path)):
        t[round(float(r['gps_tow_s']), 3)] = (float(r['ant_x_m']), float(r['ant_y_m']),
                                              float(r['ant_z_m']))
    return t


def tcs_score(data_dir, tc_csv, cfg):
    experiment_yaml = data_dir + '/experiment.yaml'
    truth = tcs_truth(data_dir + '/truth.csv')
    max_gps, pls = tcs_experiment(experiment_yaml, cfg)
    pl_map = tcs_pl_sats(data_dir + '/pl.yaml')
    signals = tcs_signal_counts(data_dir + '/rover.obs', max_gps, {pl_map[p] for p in pls})
    t0 = min(truth)
    start, duration = tcs_window(experiment_yaml)
    rows = []
    for r in csv.DictReader(open(tc_csv)):
        tow = round(float(r['gps_tow_s']), 3)
        if tow not in truth or not (t0 + start - 1e-6 <= tow <= t0 + start + duration + 1e-6):
            continue
        fixed = r.get('fixed', '') == '1'
        n = signals.get(tow, 0)
        p = (float(r['x_m']), float(r['y_m']), float(r['z_m']))
        err = math.dist(p, truth[tow])
        rows.append((tow, n, fixed, err))
    fixed_err = [e for (_, _, f, e) in rows if f]
    wrong = sum(1 for e in fixed_err if e > WRONG_FIX_M)
    refix = []
    blocked, back = False, None
    for tow, n, fixed, _ in rows:
        if n < MIN_SIGNALS:
            if back is not None:  # the previous stretch's return never fixed
                refix.append(math.inf)
                back = None
            blocked = True
            continue
        if blocked:
            blocked, back = False, tow
        if back is not None and fixed:
            refix.append(tow - back)
            back = None
    if back is not None:
        refix.append(math.inf)
    return {'epochs': len(rows), 'fixed': len(fixed_err), 'wrong': wrong,
            'sum_fixed_err': sum(fixed_err), 'max_fixed_err': max(fixed_err, default=0.0),
            'refix': refix}


def tcs_fmt_s(x):
    return 'inf' if math.isinf(x) else f'{x:.0f}'


def tcs_table(path):
    runs = {}
    for line in open(path):
        name, cfg, seed, js = line.rstrip('\n').split('\t')
        runs.setdefault((name, cfg), []).append((int(seed), json.loads(js)))
    print('| example | signals | seeds | fixed after 30 s | 3D MAE fixed (m) | max fixed (m) | '
          'wrong-fix epochs (seeds) | re-fix median / max (s) | stretches re-fixed <= 5 s | '
          'TC NEES |')
    print('|---|---|---|---|---|---|---|---|---|---|')
    for (name, cfg), rs in runs.items():
        ep = sum(r['epochs'] for _, r in rs)
        fx = sum(r['fixed'] for _, r in rs)
        mae = sum(r['sum_fixed_err'] for _, r in rs) / fx if fx else math.nan
        mx = max(r['max_fixed_err'] for _, r in rs)
        wrong = sum(r['wrong'] for _, r in rs)
        wrong_seeds = sum(1 for _, r in rs if r['wrong'] > 0)
        refix = [math.inf if t >= 1e8 else t for _, r in rs for t in r['refix']]
        ok = sum(1 for t in refix if t <= 5.0)
        rf = (f'{tcs_fmt_s(statistics.median(refix))} / {tcs_fmt_s(max(refix))}'
              if refix else '-')
        nees = [r['nees'] for _, r in rs if r.get('nees') is not None]
        nees_s = f'{statistics.mean(nees):.1f}' if nees else '-'
        print(f'| {name} | {cfg} | {len(rs)} | {fx}/{ep} ({100.0 * fx / max(ep, 1):.1f} %) | '
              f'{mae:.3f} | {mx:.3f} | {wrong} ({wrong_seeds}) | {rf} | {ok}/{len(refix)} | '
              f'{nees_s} |')


def tcs_nees(results_json, cfg):
    try:
        for c in json.load(open(results_json))['configurations']:
            if c['name'] == cfg:
                return c.get('tc_consistency', {}).get('nees')
    except (OSError, KeyError, ValueError):
        pass
    return None


if __name__ == '__main__':
    if sys.argv[1] == '--run':
        data_dir, tc_csv, results_json, cfg = sys.argv[2:6]
        s = tcs_score(data_dir, tc_csv, cfg)
        s['nees'] = tcs_nees(results_json, cfg)
        s['refix'] = [t if not math.isinf(t) else 1e9 for t in s['refix']]
        print(json.dumps(s))
    elif sys.argv[1] == '--table':
        tcs_table(sys.argv[2])
