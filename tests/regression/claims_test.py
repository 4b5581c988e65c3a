#!/usr/bin/python3
"""ctest claims.machinery: figures/claims.py on hand-made tables whose answers are known.

A fig-8 table at the paper tier where Q_n is an exact function of S (it collapses with S, not with Γ),
and a fig-A1 table with equal loose and dense v̄_x: those claims must hold. The same tables with Q_n a
function of Γ instead, and v̄_x 20 % apart, must make them fail. A row sampled without a steady verdict
must turn its claims into "not measurable"; a dense start that stops while the loose one flows
makes the packing claim fail. So the machinery, not the physics, is tested, and each
verdict is shown to be able to change.
"""
import math
import subprocess
import sys
import tempfile
from pathlib import Path

CLAIMS = Path(__file__).resolve().parents[2] / 'figures' / 'claims.py'
HEADER = ('# series k theta A f S Gamma Q Q_se Q_n Q_n_se v_s v_s_se H H_se mean_vx mean_vx_se verdict stem '
          'case_id verdict_time steady\n')


def fig8(folder, by, steady=1):
    rows, k = [], {}
    for theta in (23.0, 26.0, 29.0):
        k['fixed'] = k.get('fixed', 0) + 1
        rows.append(f"fixed {k['fixed']} {theta} 0 0 0 0 100 1 NaN NaN 0 0 10 0.1 1.4 0.01 steady fixed-{k['fixed']} x 300 1")
        for A in (0.1, 0.2, 0.3, 0.4, 0.5):
            for f in (1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0):
                w = 2 * math.pi * f
                S, G = (A * w) ** 2, A * w * w
                qn = (1 + S) ** 0.5 * (30 / theta) if by == 'S' else (1 + G) ** 0.5 * (30 / theta)
                k['sweep'] = k.get('sweep', 0) + 1
                st = steady if k['sweep'] != 1 else steady
                rows.append(f"sweep {k['sweep']} {theta} {A} {f} {S} {G} {100 * qn} 1 {qn} {0.01 * qn} 1 0.1 12 0.1 "
                            f"5 0.05 {'steady' if st else 'bound'} sweep-{k['sweep']} x 400 {st}")
    d = folder / 'fig-8'
    d.mkdir(parents=True)
    (d / 'cases.dat').write_text('# test\n# figure fig-8, tier paper, vibrochute test\n' + HEADER + '\n'.join(rows) + '\n')


def figA1(folder, dense_v, dense_verdict='steady'):
    rows = []
    for k, theta in enumerate((23.0, 26.0, 29.0), 1):
        rows.append(f"loose {k} {theta} 0 0 0 0 100 1 NaN NaN 0 0 10 0.1 1.4 0.01 steady loose-{k} x 300 1")
        ok = 1 if dense_verdict == 'steady' else 0
        rows.append(f"dense {k} {theta} 0 0 0 0 100 1 NaN NaN 0 0 10 0.1 {dense_v} 0.01 {dense_verdict} dense-{k} x 300 {ok}")
    d = folder / 'fig-A1'
    d.mkdir(parents=True)
    (d / 'cases.dat').write_text('# test\n# figure fig-A1, tier paper, vibrochute test\n' + HEADER + '\n'.join(rows) + '\n')


def verdicts(folder):
    out = folder / 'claims.md'
    subprocess.run([sys.executable, str(CLAIMS), str(folder), '--out', str(out)], check=True, capture_output=True)
    table = {}
    for line in out.read_text().splitlines():
        cells = [c.strip() for c in line.strip('|').split('|')]
        if len(cells) == 6 and cells[0] not in ('section', '---'):
            table[cells[1]] = cells[4]
    return table


def expect(table, claim_start, verdict):
    hits = [v for c, v in table.items() if c.startswith(claim_start)]
    assert hits, f'no claim starting with {claim_start!r} in {list(table)}'
    assert all(v == verdict for v in hits), f'{claim_start}: {hits}, expected {verdict}'


def main():
    with tempfile.TemporaryDirectory() as tmp:
        good, bad, unsteady = Path(tmp, 'good'), Path(tmp, 'bad'), Path(tmp, 'unsteady')
        fig8(good, 'S'); figA1(good, 1.4)
        fig8(bad, 'Gamma'); figA1(bad, 1.4 * 1.2)
        fig8(unsteady, 'S', steady=0); figA1(unsteady, 1.4)
        stops = Path(tmp, 'stops')
        fig8(stops, 'S'); figA1(stops, 0.0, 'stopping')
        g, b, u, st = verdicts(good), verdicts(bad), verdicts(unsteady), verdicts(stops)
        for theta in (23, 26, 29):
            expect(g, f'θ = {theta}°: Q_n collapses with S', 'holds')
            expect(b, f'θ = {theta}°: Q_n collapses with S', 'does not hold')
            expect(u, f'θ = {theta}°: Q_n collapses with S', 'not measurable')
            expect(g, f'θ = {theta}°: steady v̄_x independent of φ_i', 'holds')
            expect(b, f'θ = {theta}°: steady v̄_x independent of φ_i', 'does not hold')
            # A dense start that stops while the loose one flows is an answer: the claim does not hold.
            expect(st, f'θ = {theta}°: steady v̄_x independent of φ_i', 'does not hold')
            expect(g, f'θ = {theta}°: equal S', 'holds')
        expect(g, 'Q_n falls with θ at fixed S', 'holds')
        expect(g, 'max Q_n at θ = 23°', 'does not hold')  # the synthetic Q_n stays far below 100
    print('claims machinery: holds / does not hold / not measurable as planted')


if __name__ == '__main__':
    main()
