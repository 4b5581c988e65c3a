#!/usr/bin/python3
"""The paper's quantitative claims evaluated from the figures' tables (`make claims`).

Usage: figures/claims.py DATA_DIR [--out figures/out/claims.md]
DATA_DIR holds one folder per figure (cases.dat, <stem>.profile.dat, <stem>.bagnold.dat, ...), as
`make fig-N` writes them under figures/data/<tier>/ and results/paper/ keeps them. Each claim gets our
value with its standard error, the paper's value, and a verdict: holds / does not hold / not
measurable at this tier (and why). A claim is measurable only from cases sampled after a steady
verdict (cases.dat's column `steady`), so at the quick and smoke tiers most claims are reported as
values with the verdict "not measurable".

Tolerances are stated with each claim. The paper gives round numbers ("about 100", "roughly 30 times"):
a factor claim holds when our value is within 30 % of it, and fails beyond; nearly-equal claims hold
when the difference is below 10 % of the mean (and we also give it in standard errors).
"""
import argparse
import math
import sys
from pathlib import Path

import numpy as np

FACTOR_TOL = 0.30  # a round number of the paper: within 30 %
EQUAL_TOL = 0.10   # "nearly the same": within 10 %


def read_table(path):
    """Rows of a project table as dicts, by the column names of its last '# name name ...' line."""
    names, rows = None, []
    for line in Path(path).read_text().splitlines():
        if not line.strip():
            continue
        if line.startswith('#'):
            words = line[1:].split()
            if words and not words[0].isdigit() and all(not w.startswith('[') for w in words):
                names = words
            continue
        cells = line.split()
        if names is None or len(cells) != len(names):
            continue
        row = {}
        for n, c in zip(names, cells):
            try:
                row[n] = float(c)
            except ValueError:
                row[n] = c
        rows.append(row)
    return rows


def tier_of(path):
    for line in Path(path).read_text().splitlines()[:3]:
        if ', tier ' in line:
            return line.split(', tier ')[1].split(',')[0]
    return 'unknown'


class Claims:
    def __init__(self, data):
        self.data = Path(data)
        self.rows = []
        self.tiers = set()
        self.absent = []  # figures whose tables are not in the folder: their claims are not evaluated

    def cases(self, fig):
        p = self.data / fig / 'cases.dat'
        if not p.exists():
            if fig not in self.absent:
                self.absent.append(fig)
            return None
        self.tiers.add(tier_of(p))
        return read_table(p)

    def add(self, section, claim, ours, paper, verdict, why):
        self.rows.append((section, claim, ours, paper, verdict, why))


def pct(x):
    return f'{100 * x:.1f} %' if math.isfinite(x) else 'n/a'


def fmt(v, se=None, digits=3):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return 'n/a'
    s = f'{v:.{digits}g}'
    if se is not None and math.isfinite(se):
        s += f' ± {se:.2g}'
    return s


def steady(*rows):
    return all(r.get('steady', 0) == 1 for r in rows)


def unsteady_note(*rows):
    bad = [f"{r['stem']} ({r['verdict']})" for r in rows if r.get('steady', 0) != 1]
    if len(bad) > 3:
        return f'{len(bad)} of {len(rows)} cases sampled without a steady verdict, e.g. ' + ', '.join(bad[:2])
    return 'sampled without a steady verdict: ' + ', '.join(bad) if bad else ''


def factor_verdict(ours, paper, rows, tol=FACTOR_TOL):
    if not steady(*rows):
        return 'not measurable', unsteady_note(*rows)
    if not math.isfinite(ours):
        return 'not measurable', 'no value'
    ok = abs(ours / paper - 1) <= tol
    return ('holds' if ok else 'does not hold'), f'within {int(tol * 100)} % of {paper:g}' if ok else \
        f'{100 * (ours / paper - 1):+.0f} % from {paper:g} (tolerance {int(tol * 100)} %)'


def find(rows, **want):
    out = []
    for r in rows:
        if all(isinstance(r.get(k), float) and abs(r[k] - v) < 1e-6 if isinstance(v, float) else r.get(k) == v
               for k, v in want.items()):
            out.append(r)
    return out


def max_qn(c):
    fig8 = c.cases('fig-8')
    if fig8 is None:
        return
    for theta, paper in ((23.0, 100.0), (26.0, 40.0), (29.0, 25.0)):
        sweep = [r for r in find(fig8, series='sweep', theta=theta) if math.isfinite(r['Q_n'])]
        if not sweep:
            c.add('III.E, abstract', f'max Q_n at θ = {theta:g}°', 'n/a', f'≈ {paper:g}', 'not measurable', 'no cases')
            continue
        best = max(sweep, key=lambda r: r['Q_n'])
        fixed = find(fig8, series='fixed', theta=theta)
        verdict, why = factor_verdict(best['Q_n'], paper, [best] + fixed)
        c.add('III.E, abstract', f'max Q_n at θ = {theta:g}° (over the 5 × 7 sweep)',
              f"{fmt(best['Q_n'], best['Q_n_se'])} at A = {best['A']:g} d, f = {best['f']:g} f_g", f'≈ {paper:g}',
              verdict, why)


def frequency_gain(c):
    fig5 = c.cases('fig-5')
    if fig5 is None:
        return
    fixed = find(fig5, series='fixed')
    for f, paper, kind in ((1.0, 2.0, 'more than'), (5.0, 10.0, 'about')):
        r = find(fig5, series='vibrated', f=f)
        if not r:
            continue
        r = r[0]
        q = r['Q_n']
        if kind == 'more than':
            if not steady(r, *fixed):
                verdict, why = 'not measurable', unsteady_note(r, *fixed)
            else:
                ok = q > paper * (1 - FACTOR_TOL)
                verdict, why = ('holds' if ok else 'does not hold'), f'Q / Q_f {"≥" if ok else "<"} {paper * (1 - FACTOR_TOL):g}'
        else:
            verdict, why = factor_verdict(q, paper, [r] + fixed)
        c.add('III.C', f'θ = 26°, A = 0.1 d, f = {f:g} f_g: Q / Q_fixed', fmt(q, r['Q_n_se']), f'{kind} {paper:g}',
              verdict, why)


def amplitude_gain(c):
    fig6 = c.cases('fig-6')
    if fig6 is None:
        return
    fixed = find(fig6, series='fixed')
    r = find(fig6, series='vibrated', A=0.5)
    if not fixed or not r:
        return
    r, fx = r[0], fixed[0]
    verdict, why = factor_verdict(r['Q_n'], 30.0, [r, fx])
    c.add('III.D', 'θ = 26°, A = 0.5 d, f = 3 f_g: Q / Q_fixed', fmt(r['Q_n'], r['Q_n_se']), 'roughly 30', verdict, why)
    # The flowing layer's thickness above the lowest flowing bin, H - 1.75 d (not H from z = 0).
    h, hf = r['H'] - 1.75, fx['H'] - 1.75
    ratio = h / hf if hf > 0 else float('nan')
    se = ratio * math.hypot(r['H_se'] / h, fx['H_se'] / hf) if hf > 0 and h > 0 else float('nan')
    verdict, why = factor_verdict(ratio, 2.0, [r, fx], tol=0.25)
    c.add('III.D', 'θ = 26°, A = 0.5 d, f = 3 f_g: flowing thickness (H − 1.75 d) / fixed base\'s', fmt(ratio, se),
          'doubles', verdict, why + '; H − 1.75 d = ' + fmt(h) + ' against ' + fmt(hf))


def equal_q_pair(c):
    fig7 = c.cases('fig-7')
    if fig7 is None:
        return
    a = find(fig7, series='a', theta=23.0, f=5.0)
    b = find(fig7, series='a', theta=26.0, f=3.0)
    if a and b:
        a, b = a[0], b[0]
        dq = a['Q'] - b['Q']
        se = math.hypot(a['Q_se'], b['Q_se'])
        rel = abs(dq) / (0.5 * (a['Q'] + b['Q']))
        prof = profile_difference(c, 'fig-7', a['stem'], b['stem'])
        if not steady(a, b):
            verdict, why = 'not measurable', unsteady_note(a, b)
        else:
            ok = rel <= EQUAL_TOL
            verdict = 'holds' if ok else 'does not hold'
            why = f'|ΔQ| = {100 * rel:.1f} % of Q ({abs(dq) / se:.1f} σ); tolerance {int(EQUAL_TOL * 100)} %'
        if prof is not None:
            why += f'; Q_x profiles differ by {100 * prof:.1f} % (L2)'
        c.add('III.E, Fig. 7(a)', 'Q at [23°, 5 f_g] = Q at [26°, 3 f_g] (A = 0.1 d)',
              f"{fmt(a['Q'], a['Q_se'])} vs {fmt(b['Q'], b['Q_se'])}", 'nearly equal', verdict, why)
    # Fig. 7(b), a check that can fail: from each angle's Q(A) at f = 3 f_g, predict by interpolation
    # the amplitude that gives the next angle the same Q, and test the interpolant where it can be:
    # each interior grid point predicted from its neighbours, within 3 σ or 10 %.
    angles = sorted({r['theta'] for r in find(fig7, series='b')})
    for t1, t2 in zip(angles, angles[1:]):
        lo = sorted(find(fig7, series='b', theta=t1), key=lambda r: r['A'])
        hi = sorted(find(fig7, series='b', theta=t2), key=lambda r: r['A'])
        if len(hi) < 3 or not lo:
            continue
        A2 = np.array([r['A'] for r in hi])
        Q2 = np.array([r['Q'] for r in hi])
        se2 = np.array([r['Q_se'] for r in hi])
        pairs = []
        for r in lo:
            if Q2.min() <= r['Q'] <= Q2.max() and np.all(np.diff(Q2) > 0):
                pairs.append((r['A'], float(np.interp(math.log(r['Q']), np.log(Q2), A2))))
        misses = []
        for k in range(1, len(hi) - 1):
            pred = math.exp(np.interp(A2[k], [A2[k - 1], A2[k + 1]], [math.log(Q2[k - 1]), math.log(Q2[k + 1])]))
            err = abs(pred - Q2[k])
            if err > 3 * math.hypot(se2[k], 0.5 * math.hypot(se2[k - 1], se2[k + 1])) and err > EQUAL_TOL * Q2[k]:
                misses.append(f'A = {A2[k]:g}: predicted {pred:.3g}, measured {Q2[k]:.3g}')
        rows = lo + hi
        monotone = bool(np.all(np.diff(Q2) > 0))
        if not steady(*rows):
            verdict, why = 'not measurable', unsteady_note(*rows)
        elif not monotone:
            verdict, why = 'does not hold', f'Q(A) at {t2:g}° is not increasing: no interpolated equal-Q amplitude'
        elif not pairs:
            verdict, why = 'does not hold', f'no Q at {t1:g}° lies in the range of Q at {t2:g}°'
        elif misses:
            verdict, why = 'does not hold', 'the interpolant misses: ' + '; '.join(misses)
        else:
            verdict, why = 'holds', 'every interior point of Q(A) predicted by its neighbours within 3 σ or 10 %'
        ours = ', '.join(f'A = {a1:g} d at {t1:g}° ≈ A = {a2:.2f} d at {t2:g}°' for a1, a2 in pairs) or 'none'
        c.add('III.E, Fig. 7(b)', f'equal-Q pairs at f = 3 f_g, {t1:g}° → {t2:g}° (predicted from Q(A))', ours,
              'exist', verdict, why)


def profile_difference(c, fig, s1, s2):
    p1, p2 = c.data / fig / f'{s1}.profile.dat', c.data / fig / f'{s2}.profile.dat'
    if not (p1.exists() and p2.exists()):
        return None
    a = {r['z']: r['Qx'] for r in read_table(p1) if isinstance(r.get('Qx'), float)}
    b = {r['z']: r['Qx'] for r in read_table(p2) if isinstance(r.get('Qx'), float)}
    z = sorted(set(a) & set(b))
    x = np.array([a[k] for k in z]), np.array([b[k] for k in z])
    ok = np.isfinite(x[0]) & np.isfinite(x[1])
    if ok.sum() < 2:
        return None
    return float(np.linalg.norm(x[0][ok] - x[1][ok]) / np.linalg.norm(0.5 * (x[0][ok] + x[1][ok])))


def collapse(c):
    fig8 = c.cases('fig-8')
    if fig8 is None:
        return
    for theta in (23.0, 26.0, 29.0):
        rows = [r for r in find(fig8, series='sweep', theta=theta) if math.isfinite(r['Q_n']) and r['Q_n'] > 0]
        if len(rows) < 8:
            continue
        y = np.log([r['Q_n'] for r in rows])
        spread = {}
        for key in ('S', 'Gamma'):
            x = np.log([r[key] for r in rows])
            fit = np.polyval(np.polyfit(x, y, 2), x)
            spread[key] = float(np.sqrt(np.mean((y - fit) ** 2)))
        fixed = find(fig8, series='fixed', theta=theta)
        ratio = spread['S'] / spread['Gamma'] if spread['Gamma'] > 0 else float('nan')
        if not steady(*(rows + fixed)):
            verdict, why = 'not measurable', unsteady_note(*(rows + fixed))
        else:
            ok = ratio < 0.5
            verdict = 'holds' if ok else 'does not hold'
            why = f'scatter of log Q_n about a quadratic in log S is {ratio:.2f} of that in log Γ (holds below 0.5)'
        c.add('III.E, Fig. 8', f'θ = {theta:g}°: Q_n collapses with S, not with Γ',
              f"rms(log Q_n) about the fit: S {spread['S']:.3f}, Γ {spread['Gamma']:.3f}", 'collapse with S only',
              verdict, why)
        # The equal-S pairs the grid holds.
        for (a1, f1), (a2, f2) in (((0.1, 5.0), (0.5, 1.0)), ((0.2, 5.0), (0.4, 2.5)), ((0.1, 4.0), (0.2, 2.0)),
                                   ((0.2, 3.0), (0.3, 2.0))):
            p = find(fig8, series='sweep', theta=theta, A=a1, f=f1)
            q = find(fig8, series='sweep', theta=theta, A=a2, f=f2)
            if not p or not q:
                continue
            p, q = p[0], q[0]
            d = p['Q_n'] - q['Q_n']
            se = math.hypot(p['Q_n_se'], q['Q_n_se'])
            rel = abs(d) / (0.5 * (p['Q_n'] + q['Q_n']))
            if not steady(p, q, *fixed):
                verdict, why = 'not measurable', unsteady_note(p, q, *fixed)
            else:
                ok = rel <= 0.2 or abs(d) <= 3 * se
                verdict = 'holds' if ok else 'does not hold'
                why = f'ΔQ_n = {100 * rel:.0f} % ({abs(d) / se:.1f} σ); holds within 20 % or 3 σ; Γ differs {p["Gamma"] / q["Gamma"]:.2g}x'
            c.add('III.E, Fig. 8', f'θ = {theta:g}°: equal S = {p["S"]:.3g}: (A, f) = ({a1:g}, {f1:g}) vs ({a2:g}, {f2:g})',
                  f"{fmt(p['Q_n'], p['Q_n_se'])} vs {fmt(q['Q_n'], q['Q_n_se'])}", 'equal Q_n', verdict, why)
    # Q_n falls with theta at fixed S.
    grid = {}
    for r in find(fig8, series='sweep'):
        grid.setdefault((r['A'], r['f']), {})[r['theta']] = r
    ordered, total, rows = 0, 0, []
    for cell in grid.values():
        if all(t in cell for t in (23.0, 26.0, 29.0)):
            total += 1
            rows += list(cell.values())
            if cell[23.0]['Q_n'] > cell[26.0]['Q_n'] > cell[29.0]['Q_n']:
                ordered += 1
    if total:
        frac = ordered / total
        fixed = find(fig8, series='fixed')
        if not steady(*(rows + fixed)):
            verdict, why = 'not measurable', unsteady_note(*(rows + fixed))
        else:
            verdict = 'holds' if frac >= 0.8 else 'does not hold'
            why = 'holds when Q_n(23°) > Q_n(26°) > Q_n(29°) at ≥ 80 % of the (A, f) points'
        c.add('III.E, Fig. 8', 'Q_n falls with θ at fixed S', f'{ordered} of {total} (A, f) points ordered',
              'falls', verdict, why)


def flow_range(c):
    rows = []
    for fig in ('fig-2', 'fig-4', 'fig-8', 'fig-A1'):  # any one will do: a missing one is not "absent" here
        t = c.cases(fig) if (c.data / fig / 'cases.dat').exists() else None
        if t:
            rows = [r for r in t if r['series'] in ('fixed', 'loose')]
            break
    if rows:
        ok = [r for r in rows if r['verdict'] == 'steady']
        tiers = c.tiers
        verdict = 'holds' if len(ok) == len(rows) else ('does not hold' if 'paper' in tiers else 'not measurable')
        why = ', '.join(f"{r['theta']:g}°: {r['verdict']} at t = {r['verdict_time']:g}" for r in rows)
        c.add('III.A', 'fixed base: steady flow at θ = 23, 26, 29°', why, 'steady', verdict,
              '' if verdict == 'holds' else 'a case not confirmed steady')
    fr = c.cases('flow-range')
    if fr is None:
        c.add('III.A', 'fixed base stops below 23°, accelerates above 29°; vibration makes a layer flow below 23°', 'n/a',
              '', 'not measurable', 'run `make flow-range` (the claims target does)')
        return
    for r, want, text in ((find(fr, series='fixed', theta=21.0), 'stopping', 'fixed base at 21°: the flow stops'),
                          (find(fr, series='fixed', theta=31.0), 'accelerating', 'fixed base at 31°: the flow accelerates'),
                          (find(fr, series='vibrated'), 'steady', 'vibrated base at 21° (A = 0.3 d, f = 3 f_g): a layer flows')):
        if not r:
            continue
        r = r[0]
        if r['verdict'] in ('fixed', 'bound', 'none', 'transient'):
            verdict, why = 'not measurable', f"verdict {r['verdict']}: the detector was not asked or gave none by the bound"
        else:
            moving = r['verdict'] in ('steady', 'accelerating') and r['mean_vx'] > 0.01 if want == 'steady' else True
            ok = r['verdict'] == want and moving
            verdict = 'holds' if ok else 'does not hold'
            why = f"verdict {r['verdict']} at t = {r['verdict_time']:g}"
        c.add('III.A', text, f"v̄_x = {fmt(r['mean_vx'], r['mean_vx_se'])}, {r['verdict']}", want, verdict, why)


def packing(c):
    a1 = c.cases('fig-A1')
    if a1 is None:
        return
    for theta in (23.0, 26.0, 29.0):
        lo, de = find(a1, series='loose', theta=theta), find(a1, series='dense', theta=theta)
        if not lo or not de:
            continue
        lo, de = lo[0], de[0]
        d = lo['mean_vx'] - de['mean_vx']
        se = math.hypot(lo['mean_vx_se'], de['mean_vx_se'])
        # One start flowing steadily while the other stops is an answer, not a missing one.
        stops = [r for r in (lo, de) if r['verdict'] == 'stopping']
        if len(stops) == 1 and steady(*[r for r in (lo, de) if r is not stops[0]]):
            verdict = 'does not hold'
            why = f"the {stops[0]['series']} start stops (verdict stopping at t = {stops[0]['verdict_time']:g}), the other flows"
        elif not steady(lo, de):
            verdict, why = 'not measurable', unsteady_note(lo, de)
        else:
            ok = abs(d) <= 3 * se or abs(d) <= 0.03 * abs(lo['mean_vx'])
            verdict = 'holds' if ok else 'does not hold'
            why = f'Δ = {d:+.3g} ({abs(d) / se:.1f} σ, {100 * abs(d) / lo["mean_vx"]:.1f} %); holds within 3 σ or 3 %'
        c.add('App. A, Fig. A1', f'θ = {theta:g}°: steady v̄_x independent of φ_i (0.22 vs 0.55)',
              f"{fmt(lo['mean_vx'], lo['mean_vx_se'])} vs {fmt(de['mean_vx'], de['mean_vx_se'])}", 'equal', verdict, why)


def linearity(rows_of_profile):
    """rms residual of a straight line through the shown v_x points, relative to the mean v_x."""
    z = np.array([r['z'] for r in rows_of_profile])
    v = np.array([r['vx'] for r in rows_of_profile])
    if len(z) < 4:
        return float('nan')
    res = v - np.polyval(np.polyfit(z, v, 1), z)
    return float(np.sqrt(np.mean(res ** 2)) / abs(np.mean(v)))


def profile_rows(c, fig, stem):
    p = c.data / fig / f'{stem}.profile.dat'
    return read_table(p) if p.exists() else []


def shown(rows):
    """The bins the paper's display rule shows (se <= 2 %: the table's vx_ok flag)."""
    return [r for r in rows if r.get('vx_ok') == 1 and math.isfinite(r.get('vx', float('nan')))]


def shown_profile(c, fig, stem):
    return shown(profile_rows(c, fig, stem))


def measured_profile(c, fig, stem):
    """The bins the display rule shows when at least 4 pass; otherwise, so that a slow, noisy flow (the
    fixed base at 23 deg) is still judged, the bins from 1.75 d up with se <= 10 % of v_x. Returns (rows, note)."""
    rows = profile_rows(c, fig, stem)
    rule = shown(rows)
    if len(rule) >= 4:
        return rule, ''
    good = [r for r in rows if r['z'] >= 1.75 and math.isfinite(r.get('vx', float('nan'))) and
            math.isfinite(r.get('vx_se', float('nan'))) and r['vx_se'] <= 0.1 * abs(r['vx'])]
    return good, f'; {len(rule)} bins pass the display rule (se ≤ 2 %), so the {len(good)} with se ≤ 10 % are used'


def profiles(c):
    fig4, fig5 = c.cases('fig-4'), c.cases('fig-5')
    fixed_nl = []
    if fig4:
        for r in find(fig4, series='fixed'):
            prof, note = measured_profile(c, 'fig-4', r['stem'])
            nl = linearity(prof)
            top = max((p['vx'] for p in prof), default=float('nan'))
            fixed_nl.append(nl)
            if not steady(r):
                verdict, why = 'not measurable', unsteady_note(r)
            elif not math.isfinite(nl):
                verdict, why = 'not measurable', f'fewer than 4 bins measured well enough to fit a line{note}'
            else:
                ok = nl <= 0.05 and abs(r['v_s']) <= 0.1 * top
                verdict = 'holds' if ok else 'does not hold'
                why = f'rms residual of a line {100 * nl:.1f} % of mean v_x (≤ 5 %), v_s / v_top = {r["v_s"] / top:.2f} (≤ 0.1)' + note
            c.add('III.B, Fig. 4', f'fixed base θ = {r["theta"]:g}°: v_x(z) nearly linear, v_s ≈ 0',
                  f'nonlinearity {pct(nl)}, v_s = {fmt(r["v_s"], r["v_s_se"])}', 'linear, v_s ≈ 0', verdict, why)
    if fig5:
        ref = min((x for x in fixed_nl if math.isfinite(x)), default=float('nan'))
        for r in find(fig5, series='vibrated'):
            nl = linearity(shown_profile(c, 'fig-5', r['stem']))
            if not steady(r):
                verdict, why = 'not measurable', unsteady_note(r)
            elif not math.isfinite(ref):
                verdict, why = 'not measurable', 'no fixed-base profile to compare (make fig-4)'
            else:
                ok = nl > 2 * ref
                verdict = 'holds' if ok else 'does not hold'
                why = f'nonlinearity {100 * nl:.1f} % against the fixed bases\' {100 * ref:.1f} % (holds above twice)'
            c.add('III.C, Fig. 5', f'vibrated A = 0.1 d, f = {r["f"]:g} f_g: v_x(z) not linear',
                  f'nonlinearity {pct(nl)}', 'non-linear', verdict, why)


def bagnold(c):
    a2 = c.cases('fig-A2')
    if a2 is None:
        return
    def rms_of(r):
        p = c.data / 'fig-A2' / f"{r['stem']}.bagnold.dat"
        rows = [x for x in read_table(p) if x.get('used') == 1 and math.isfinite(x.get('general', float('nan')))]
        if len(rows) < 3:
            return float('nan')
        res = np.array([x['vx'] - x['general'] for x in rows])
        return float(np.sqrt(np.mean(res ** 2)) / np.mean([x['vx'] for x in rows]))
    for series, key, label in (('f', 'f', 'A = 0.1 d, f = 1 → 3 → 5 f_g'), ('A', 'A', 'f = 3 f_g, A = 0.1 → 0.3 → 0.5 d')):
        rows = sorted(find(a2, series=series), key=lambda r: r[key])
        rms = [rms_of(r) for r in rows]
        ours = ', '.join(pct(x) for x in rms)
        if not steady(*rows):
            verdict, why = 'not measurable', unsteady_note(*rows)
        elif not all(math.isfinite(x) for x in rms):
            verdict, why = 'not measurable', 'a fit failed'
        else:
            worse = all(b > a for a, b in zip(rms, rms[1:]))
            good = series == 'A' or rms[0] <= 0.05
            verdict = 'holds' if worse and good else 'does not hold'
            why = 'relative rms residual of the generalised Bagnold fit grows' + ('' if worse else ' not monotonically') + \
                  ('' if series == 'A' else f'; at (0.1, 1) {100 * rms[0]:.1f} % (good below 5 %)')
        c.add('App. B, Fig. A2', f'Bagnold fit good at (0.1 d, 1 f_g), worse as A and f grow: {label}', ours,
              'worse with A and f', verdict, why)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('data', help='folder with one sub-folder per figure (figures/data/<tier> or results/paper)')
    ap.add_argument('--out', default='figures/out/claims.md')
    args = ap.parse_args()
    if not Path(args.data).is_dir():
        sys.exit(f'error: {args.data}: no such folder (run `make claims FIDELITY=...` to produce it)')
    c = Claims(args.data)
    for f in (max_qn, frequency_gain, amplitude_gain, equal_q_pair, collapse, flow_range, packing, profiles, bagnold):
        f(c)
    for fig in c.absent:
        c.add('—', f'every claim read from {fig}', 'n/a', '', 'not measurable',
              f'{fig} is not in {args.data} (not run or not published at this tier)')
    tiers = ', '.join(sorted(c.tiers)) or 'none'
    counts = {v: sum(1 for r in c.rows if r[4] == v) for v in ('holds', 'does not hold', 'not measurable')}
    lines = [f'# The paper\'s claims against our numbers', '',
             f'Read from `{args.data}` (tier: {tiers}). ' + (
                 'At this tier the flows are not sampled at steady state: values are shown, verdicts are '
                 '"not measurable".' if 'paper' not in c.tiers else 'Paper tier: sampled after steady verdicts.'),
             f'{counts["holds"]} hold, {counts["does not hold"]} do not hold, {counts["not measurable"]} not measurable.',
             '', '| section | claim | ours | paper | verdict | why |', '|---|---|---|---|---|---|']
    for r in c.rows:
        lines.append('| ' + ' | '.join(str(x).replace('|', '/') for x in r) + ' |')
    text = '\n'.join(lines) + '\n'
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(text)
    print(text)
    print(f'[claims] {args.out}')


if __name__ == '__main__':
    main()
