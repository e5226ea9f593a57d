#!/usr/bin/env python3
# Code-minus-carrier (CMC = C1C - lambda_L1 * L1C) statistics of GPS L1 C/A per satellite arc,
# the measurement behind the code rows of the estimator's receiver-class table
# (src/gnss/receiver_class.cpp, docs/ls.md "Receiver classes"). CMC holds the code multipath and
# noise of ONE receiver (the carrier's are millimetres) plus 2x the ionosphere and the
# ambiguity, which a per-arc linear fit removes (and with it the slowest part of the multipath:
# the autocorrelation at long lags is biased low, tau is a lower bound).
#
# Prints the CMC RMS per C/N0 bin and the autocorrelation pooled over arcs at lags in seconds.
# Plain Python 3, no packages. Usage:
#   bench/receiver_class_cmc.py RINEX3_OBS RATE_HZ
# The two recordings of the table (2026-12-23):
#   u-blox F9P walk (../shared/data/rtklibexplorer_gnss_imu/walk_0827/gnss_1730.ubx; not in
#   tests/data): convbin -r ubx -od -os -o walk.obs gnss_1730.ubx; bench/receiver_class_cmc.py
#   walk.obs 4  ->  RMS 0.21 m at 45-50 dB-Hz, 0.37 m at 35-40; acf 0.66 (1 s), 0.53 (5 s),
#   0.36 (10 s), 0.17 (15 s)
#   Septentrio mosaic-X5 static pair: bench/receiver_class_cmc.py
#   tests/data/matrtklib_static_mosaic/rover.obs 1  ->  RMS 0.13 m at 45-50 dB-Hz, 0.48 m at
#   35-40, 0.50 m at 30-35; acf 0.91 (1 s), 0.60 (3 s), 0.32 (5 s) (base.obs: the same within
#   0.07 m and 0.03)
import math
import sys

LAMBDA_L1_M = 299792458.0 / 1575.42e6
def read(path):
    types = {}; epochs = []; hdr = True
    with open(path) as f:
        for line in f:
            if hdr:
                if 'SYS / # / OBS TYPES' in line and line[0] != ' ':
                    sysl = line[0]; n = int(line[3:6]); types[sysl] = line[7:58].split()
                    last = sysl
                elif 'SYS / # / OBS TYPES' in line:
                    types[last] += line[7:58].split()
                if 'END OF HEADER' in line: hdr = False
                continue
            if line.startswith('>'):
                p = line[1:].split(); t = int(p[3])*3600 + int(p[4])*60 + float(p[5])
                epochs.append((t, {})); continue
            s = line[0:3]
            if s[0] != 'G': continue
            ty = types['G']; vals = {}
            for i, name in enumerate(ty):
                fld = line[3 + 16*i: 3 + 16*i + 14]
                lli = line[3 + 16*i + 14: 3 + 16*i + 15] if len(line) > 3+16*i+14 else ' '
                try: vals[name] = (float(fld), lli.strip())
                except ValueError: pass
            epochs[-1][1][s] = vals
    return epochs
def arcs(epochs):
    out = {}
    for t, sats in epochs:
        for s, v in sats.items():
            if 'C1C' not in v or 'L1C' not in v: continue
            cmc = v['C1C'][0] - LAMBDA_L1_M * v['L1C'][0]
            slip = v['L1C'][1] != '' and int(v['L1C'][1]) % 2 == 1
            cn0 = v.get('S1C', (0, ''))[0]
            a = out.setdefault(s, [[]])
            if a[-1] and (slip or t - a[-1][-1][0] > 1.5 or abs(cmc - a[-1][-1][1]) > 10):
                a.append([])
            a[-1].append((t, cmc, cn0))
    return [arc for s in out for arc in out[s] if len(arc) > 40]
def detrend(arc):
    n = len(arc); tm = sum(a[0] for a in arc)/n; cm = sum(a[1] for a in arc)/n
    stt = sum((a[0]-tm)**2 for a in arc); sct = sum((a[0]-tm)*(a[1]-cm) for a in arc)
    b = sct/stt
    return [(a[0], a[1]-cm-b*(a[0]-tm), a[2]) for a in arc]
ep = read(sys.argv[1]); rate = float(sys.argv[2])
ars = [detrend(a) for a in arcs(ep)]
allr = [r for a in ars for r in a]
print('arcs', len(ars), 'samples', len(allr), 'span_s', ep[-1][0]-ep[0][0])
print('CMC rms all %.3f m' % math.sqrt(sum(r[1]**2 for r in allr)/len(allr)))
for lo in range(20, 56, 5):
    b = [r[1] for r in allr if lo <= r[2] < lo+5]
    if len(b) > 20: print('  C/N0 %d-%d dB-Hz: rms %.3f m (n=%d)' % (lo, lo+5, math.sqrt(sum(x*x for x in b)/len(b)), len(b)))
var = sum(r[1]**2 for r in allr)/len(allr)
for lag_s in [0.25, 0.5, 1, 2, 3, 5, 7, 10, 15, 20, 30, 45, 60]:
    k = int(round(lag_s*rate))
    if k < 1: continue
    num = 0; cnt = 0
    for a in ars:
        for i in range(len(a)-k):
            if abs(a[i+k][0]-a[i][0]-lag_s) < 0.1:
                num += a[i][1]*a[i+k][1]; cnt += 1
    if cnt > 50: print('  lag %5.2f s: acf %.3f (n=%d)' % (lag_s, num/cnt/var, cnt))
