#!/usr/bin/env python3
"""Helper of bench/soak.sh (standard library and psutil, Debian python3-psutil).

  soak_monitor.py sample ROOT_PID SCREEN_FILE OUT_CSV [period s (1.0)]
      Every period, until ROOT_PID ends: the resident set size (psutil's rss, as VmRSS in kB) of every `lmp` and
      `shellfe` process below ROOT_PID (the mpirun of the soak run; the spawned shellfe is a child of mpirun too,
      and processes of other runs on the machine are not looked at), with the last DEM step printed on the
      run's screen file (thermo lines). Rows: time_s, step, pid, name, rss_kB.
  soak_monitor.py memory OUT_CSV EVERY EXCHANGES
      Markdown rows: per process, RSS at 10 %, 50 %, 100 % of the exchanges, the growth in kB per 1000 exchanges
      (least squares over the second half) and the scatter about that line.
  soak_monitor.py balance SCREEN_FILE EVERY
      The force balance from the thermo lines (step atoms ke f_cpl[1..3] f_cpl[7..12] weight).
  soak_monitor.py valgrind LOG
      "definitely lost" and "indirectly lost" bytes of one valgrind log, in total and in the loss records with
      a frame in our executables (build/lmp, build/shellfe/shellfe: dspile's code is linked into them).
"""
import argparse
import csv
import os
import re
import time

import psutil

NAMES = ('lmp', 'shellfe')


def rss_of(proc):
    """(name, resident set size kB) of a psutil.Process, or None; the name is the executable's (valgrind runs show
    up as memcheck, not sampled), None also for a process that ended meanwhile."""
    try:
        name = proc.name()
        if name not in NAMES:
            return None
        return name, proc.memory_info().rss // 1024
    except (psutil.NoSuchProcess, psutil.AccessDenied):
        return None


def thermo_rows(path):
    rows = []
    try:
        lines = open(path, errors='replace').read().splitlines()
    except OSError:
        return rows
    for line in lines:
        f = line.split()
        if len(f) == 13 and f[0].isdigit():
            try:
                rows.append([int(f[0])] + [float(x) for x in f[1:]])
            except ValueError:
                pass
    return rows


def last_step(path):
    """Last thermo step of the screen file (read from the end: the file grows during the run)."""
    try:
        with open(path, 'rb') as fh:
            fh.seek(0, 2)
            size = fh.tell()
            fh.seek(max(0, size - 8192))
            tail = fh.read().decode(errors='replace').splitlines()
    except OSError:
        return -1
    for line in reversed(tail):
        f = line.split()
        if len(f) == 13 and f[0].isdigit():
            return int(f[0])
    return -1


def sample(root, screen, out, period=1.0):
    t0 = time.time()
    with open(out, 'w') as fh:
        fh.write('time_s,step,pid,name,rss_kB\n')
        try:
            top = psutil.Process(root)
        except psutil.NoSuchProcess:
            return
        while True:
            try:  # a zombie mpirun (exited, not yet reaped) ends the sampling too
                if top.status() == psutil.STATUS_ZOMBIE:
                    break
                below = top.children(recursive=True)
            except psutil.NoSuchProcess:
                break
            t = time.time() - t0
            step = last_step(screen)
            for proc in below:
                r = rss_of(proc)
                if r:
                    fh.write(f'{t:.2f},{step},{proc.pid},{r[0]},{r[1]}\n')
            fh.flush()
            time.sleep(period)


def fit(xs, ys):
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else 0.0
    res = [y - my - b * (x - mx) for x, y in zip(xs, ys)]
    return b, (sum(r * r for r in res) / max(1, n - 2)) ** 0.5


def memory(samples, every, exchanges):
    every, exchanges = int(every), int(exchanges)
    procs = {}
    with open(samples, newline='') as fh:
        for r in csv.DictReader(fh):
            procs.setdefault((r['name'], int(r['pid'])), []).append(
                (float(r['time_s']), int(r['step']) // every, int(r['rss_kB'])))
    rows = []
    for (name, pid), s in sorted(procs.items(), key=lambda kv: (NAMES.index(kv[0][0]), kv[0][1])):
        s = [x for x in s if x[1] >= 0]
        if not s:
            continue

        def at(frac):
            target = frac * exchanges
            return min(s, key=lambda x: (abs(x[1] - target), -x[0]))[2]
        half = [x for x in s if x[1] >= exchanges / 2]
        b, sd = fit([x[1] for x in half], [x[2] for x in half]) if len(half) > 2 else (float('nan'), float('nan'))
        peak = max(x[2] for x in s)
        rows.append(f'| {name} (pid {pid}) | {at(0.1)} | {at(0.5)} | {s[-1][2]} | {peak} | {b * 1000:+.3g} | '
                    f'{sd:.3g} | {len(s)} |')
    return '\n'.join(rows)


def balance(screen, every):
    every = int(every)
    rows = [r for r in thermo_rows(screen) if r[0] > 0]
    if not rows:
        return 'no thermo lines'

    def res(r):
        f = r[3:6]
        react = [r[6 + k] + r[9 + k] for k in range(3)]
        w = r[12]
        plate = max(abs(f[k] + react[k]) for k in range(3)) / w        # sent force + support reactions = 0
        grains = (abs(f[0]) + abs(f[1]) + abs(f[2] + w)) / w           # sent force = the grains' weight, -z
        return plate, grains, f[2], react[2], w
    n = len(rows)
    # settled: from 5 % of the run, at least 1000 exchanges in (the grains settle within the first ~200)
    n_ex = rows[-1][0] // every
    settled = [r for r in rows if r[0] // every >= min(n_ex, max(0.05 * n_ex, 1000))]
    out = []
    for label, r in (('start (first thermo line after settling)', settled[0]), ('end', rows[-1])):
        p, g, fz, rz, w = res(r)
        out.append(f'| {label}: exchange {r[0] // every} | {fz:.10g} | {rz:.10g} | {w:.10g} | {p:.2e} | {g:.2e} |')
    first = [r for r in settled if r[0] // every < n_ex / 2]
    second = [r for r in settled if r[0] // every >= n_ex / 2]
    for label, part in (('worst, settled first half', first), ('worst, second half', second)):
        if part:
            out.append(f'| {label} ({len(part)} thermo lines) | | | | {max(res(r)[0] for r in part):.2e} | '
                       f'{max(res(r)[1] for r in part):.2e} |')
    out.append(f'| worst during the settling (exchanges < {settled[0][0] // every}) | | | | '
               f'{max([res(r)[0] for r in rows if r[0] < settled[0][0]] or [0]):.2e} | |')
    return '\n'.join(out)


def valgrind(log):
    """Totals of the LEAK SUMMARY, and the part whose allocation stack has a frame of our code: a function of
    build/lmp or build/shellfe/shellfe other than `main` (lmp's main is LIGGGHTS' own main, and both mains only
    call MPI_Init / MPI_Finalize / LIGGGHTS' input loop, whose one-time allocations are Open MPI's, PETSc's or
    LIGGGHTS'). Prints: total_definite total_indirect ours_definite ours_indirect errors ours_blocks
    ours_functions (the first frame of our code in each of our records)."""
    txt = open(log, errors='replace').read()
    tot = {}
    for kind in ('definitely', 'indirectly'):
        m = re.search(kind + r' lost: ([\d,]+) bytes in ([\d,]+) blocks', txt)
        tot[kind] = int(m.group(1).replace(',', '')) if m else 0
    ours = {'definitely': 0, 'indirectly': 0}
    nblocks, funcs = 0, []
    build = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'build'))
    # loss records: "==PID== N bytes in M blocks are definitely lost in loss record i of n" + stack lines
    for b in re.split(r'\n==\d+==\s*\n', txt):
        m = re.search(r'([\d,]+) (?:\([\d,]+ direct, ([\d,]+) indirect\) )?bytes in ([\d,]+) blocks are '
                      r'(definitely|indirectly) lost', b)
        if not m:
            continue
        frames = [l.split(': ', 1)[1] for l in b.splitlines() if re.match(r'==\d+==\s+(at|by) 0x', l)]
        mine = [f for f in frames if '(in ' + build in f and not f.startswith('main (')]
        if not mine:
            continue
        total, extra = int(m.group(1).replace(',', '')), ''
        if m.group(2):  # "T (D direct, I indirect) bytes ... definitely lost": D is this record's own; the
            total -= int(m.group(2).replace(',', ''))  # I bytes have their own "indirectly lost" records
            extra = f' (+{m.group(2)} B indirectly lost behind it)'
        ours[m.group(4)] += total
        if m.group(4) == 'definitely':
            nblocks += int(m.group(3).replace(',', ''))
            fn = re.sub(r' \(in /.*', '', mine[0]).replace('(anonymous namespace)', '{anon}')
            funcs.append(f"{re.sub(r'[(].*', '', fn).strip()}: {total} B{extra}")
    errs = re.search(r'ERROR SUMMARY: ([\d,]+) errors', txt)
    return (f"{tot['definitely']} {tot['indirectly']} {ours['definitely']} {ours['indirectly']} "
            f"{errs.group(1).replace(',', '') if errs else '?'} {nblocks} {'; '.join(funcs) or '-'}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest='cmd', required=True)
    p = sub.add_parser('sample')
    p.add_argument('root_pid', type=int)
    p.add_argument('screen_file')
    p.add_argument('out_csv')
    p.add_argument('period', type=float, nargs='?', default=1.0)
    p = sub.add_parser('memory')
    p.add_argument('out_csv')
    p.add_argument('every')
    p.add_argument('exchanges')
    p = sub.add_parser('balance')
    p.add_argument('screen_file')
    p.add_argument('every')
    sub.add_parser('valgrind').add_argument('log')
    a = ap.parse_args()
    if a.cmd == 'sample':
        sample(a.root_pid, a.screen_file, a.out_csv, a.period)
    elif a.cmd == 'memory':
        print(memory(a.out_csv, a.every, a.exchanges))
    elif a.cmd == 'balance':
        print(balance(a.screen_file, a.every))
    else:
        print(valgrind(a.log))


if __name__ == '__main__':
    main()
