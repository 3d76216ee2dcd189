#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Where the time of System::step() goes, per part, from callgrind or perf (bench/report/profile.md).

  callgrind: instruction counts (deterministic). Two runs A and B of the same case that differ only in the
  number of timed steps give B - A, the cost of exactly those steps (no setup, no warm-up):
    valgrind --tool=callgrind --dump-instr=yes --callgrind-out-file=A.out build-prof/app/granutherm \
        bench b1 --warmup 200 --steps 1
    ... --callgrind-out-file=B.out ... --steps 801
    bench/profile_parts.py callgrind --bin build-prof/app/granutherm A.out B.out --steps 800 --particles 8000
  (one file: the whole run, setup included). The binary needs line tables: a Release build with -g
  (CMAKE_CXX_FLAGS=-g; GCC emits the same machine code with and without -g).

  perf: task-clock samples of the whole process (CPU time, so the load of other jobs does not enter the
  shares; the warm-up and setup are in them):
    perf record -e task-clock -F 2000 -o p.data build-prof/app/granutherm bench b1 --steps 3000
    bench/profile_parts.py perf --bin build-prof/app/granutherm p.data

The pair and wall passes are split by source line: every instruction goes to the line of the pass's own
body it was inlined into (addr2line -i, outermost frame in system_forces.cpp, or system_pairs.cpp for the pair
pass and its lane kernel where that file exists), and the line ranges of the sections are found from the
section comments of the source (--src, default: this checkout).
"""
import argparse
import collections
import os
import re
import subprocess
import sys

SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')


# ---- callgrind format ----------------------------------------------------------------------------------
def parse_callgrind(path):
    """cost[(fn, file, line, addr)] = [self Ir, Ir of calls made there]; edges[(fn, callee)] = inclusive Ir;
    calls[(fn, callee)] = call count; total Ir."""
    tabs = {'fn': {}, 'fl': {}, 'ob': {}}

    def name(tab, s):
        m = re.match(r'\((\d+)\)\s*(.*)', s.strip())
        if not m:
            return s.strip()
        if m.group(2):
            tabs[tab][m.group(1)] = m.group(2)
        return tabs[tab].get(m.group(1), '?' + m.group(1))

    positions, last = ['line'], [0, 0]
    cost = collections.defaultdict(lambda: [0, 0])
    edges, calls = collections.defaultdict(int), collections.defaultdict(int)
    fl = cur = fn = cfn = None
    pending, total = None, 0
    with open(path) as f:
        for raw in f:
            line = raw.rstrip('\n')
            if not line:
                continue
            if line[0].isdigit() or line[0] in '+-*':
                parts = line.split()
                pos = []
                for i, p in enumerate(parts[:len(positions)]):
                    if p == '*':
                        v = last[i]
                    elif p[0] in '+-':
                        v = last[i] + int(p[0] + p[1:], 0)
                    else:
                        v = int(p, 0)
                    last[i] = v
                    pos.append(v)
                d = dict(zip(positions, pos))
                v = int(parts[len(positions)]) if len(parts) > len(positions) else 0
                key = (fn, cur, d.get('line', 0), d.get('instr', 0))
                if pending is not None:
                    cost[key][1] += v
                    edges[(fn, cfn)] += v
                    calls[(fn, cfn)] += pending
                    pending = None
                else:
                    cost[key][0] += v
            elif line.startswith('positions:'):
                positions = line.split()[1:]
            elif line.startswith('summary:') or line.startswith('totals:'):
                total = int(line.split()[1])
            elif '=' in line:
                k, val = line.split('=', 1)
                if k == 'fl':
                    fl = cur = name('fl', val)
                elif k in ('fi', 'fe'):
                    cur = name('fl', val)
                elif k == 'fn':
                    fn, cur = name('fn', val), fl
                elif k == 'cfn':
                    cfn = name('fn', val)
                elif k in ('cfl', 'cfi'):
                    name('fl', val)
                elif k in ('ob', 'cob'):
                    name('ob', val)
                elif k == 'calls':
                    pending = int(val.split()[0])
    return dict(cost), dict(edges), dict(calls), total


def difference(a, b):
    """b - a for each of the four results of parse_callgrind."""
    cost = {}
    for k in set(a[0]) | set(b[0]):
        x, y = a[0].get(k, [0, 0]), b[0].get(k, [0, 0])
        if x != y:
            cost[k] = [y[0] - x[0], y[1] - x[1]]
    edges = {k: b[1].get(k, 0) - a[1].get(k, 0) for k in set(a[1]) | set(b[1])}
    calls = {k: b[2].get(k, 0) - a[2].get(k, 0) for k in set(a[2]) | set(b[2])}
    return cost, edges, calls, b[3] - a[3]


# ---- source sections ---------------------------------------------------------------------------------
def find(lines, pat, start=0):
    for i in range(start, len(lines)):
        if re.search(pat, lines[i]):
            return i + 1  # 1-based
    raise SystemExit(f'profile_parts: no line matching {pat!r} in the source')


def sections(src):
    """[(name, first, last)] of the pair pass and the wall pass (system_forces.cpp), and of the conduction
    pass (contact_conduction.cpp); single-line sections take precedence."""
    L = open(os.path.join(src, 'dem/src/system_forces.cpp')).read().splitlines()
    if os.path.exists(os.path.join(src, 'dem/src/system_pairs.cpp')):
        pair = pair_sections(src)
        p1 = 0
    else:
        pair, p1 = old_pair_sections(L)
    w0 = find(L, r'void System::wall_pass\(', p1)
    wl = find(L, r'for \(size_t s = s0; s < s1; \+\+s\)', w0)
    an = find(L, r'if \(WSF\[s\] != kNoSurface\)', wl)
    qy = find(L, r'analytic_->query(_groups)?\(', an)
    pl = find(L, r'else if \(WL\.shape == Wall::Shape::plane\)', an)
    ov = find(L, r'const double delta = std::isfinite\(dist\)', pl)
    ws, wt = find(L, r'// 2\. separated', ov), find(L, r'// 3\. touching', ov)
    wlaw, wled = find(L, r'Law::eval\(', wt), find(L, r'// 4\. ledger', wt)
    wsto = find(L, r'// 5\. the new state', wled)
    w1 = find(L, r'^}', wsto)
    wall = [('analytic query (ScrewBarrelWalls::query)', qy, qy), ('contact law (Law::eval)', wlaw, wlaw),
            ('loop head', wl, an - 1), ('analytic: slot checks, find_surface', an, pl - 1),
            ('plane/cylinder distance', pl, ov - 1), ('overlap test', ov, ws - 1), ('contact ends', ws, wt - 1),
            ('touching: inputs, force, torques', wt, wled - 1), ('per-contact ledger', wled, wsto - 1),
            ('slot state store', wsto, w1), ('prologue', 0, wl - 1)]
    C = open(os.path.join(src, 'coupling/src/contact_conduction.cpp')).read().splitlines()
    h1 = find(C, r'// pass 1:')
    h2 = find(C, r'// pass 2:', h1)
    heat = [('pass 1: flux of every pair slot', h1, h2 - 1), ('pass 2: sum per sphere, walls, update', h2, len(C))]
    return pair, wall, heat


def pair_sections(src):
    """The pair pass of system_pairs.cpp (the separation test split from the lane kernel): its sections, by
    line of that file (the kernel pair_lanes_* is a function of its own, its lines in the same file)."""
    L = open(os.path.join(src, 'dem/src/system_pairs.cpp')).read().splitlines()
    k0 = find(L, r'inline void pair_lanes\(')
    kl = find(L, r'for \(int k = 0; k < n; \+\+k\)', k0)
    klaw = find(L, r'Law::eval\(', kl)
    kled = find(L, r'// ledger:', klaw)
    kst = find(L, r'// the new state of the slot', kled)
    k1 = find(L, r'^}', kst)
    p0 = find(L, r'void System::pair_pass\(', k1)
    sep = find(L, r'// 1\. the separation test', p0)
    lst = find(L, r'// 2\. the touching slots', sep)
    gat = find(L, r'// 3\. the touching contacts', lst)
    call = find(L, r'\(uniform \? lanes_uniform : lanes_mixed\)', gat)
    ordr = find(L, r'// 4\. in slot order', call)
    p1 = find(L, r'^}', ordr)
    return [('lanes: contact law (Law::eval, inlined)', klaw, klaw),
            ('lanes: normal, overlap, inputs', k0, klaw - 1), ('lanes: force, torques', klaw + 1, kled - 1),
            ('lanes: per-contact ledger', kled, kst - 1), ('lanes: state out', kst, k1),
            ('separation test (all slots)', sep, lst - 1), ('touching list', lst, gat - 1),
            ('gather into the lanes', gat, call - 1), ('kernel call', call, call),
            ('scatter of the slot state', call + 1, ordr - 1),
            ('in slot order: separated slots, overlap watch, sums', ordr, p1), ('prologue', p0, sep - 1)]


def old_pair_sections(L):
    """The scalar pair pass of system_forces.cpp (before system_pairs.cpp): its sections and last line."""
    p0 = find(L, r'void System::pair_pass\(')
    loop = find(L, r'for \(size_t s = s0; s < s1; \+\+s\)', p0)
    sep, tch = find(L, r'// 1\. separated', loop), find(L, r'// 2\. touching', loop)
    law, led = find(L, r'Law::eval\(', tch), find(L, r'// 3\. ledger', tch)
    sto, tail = find(L, r'// 4\. the new state', led), find(L, r'double\* A = ts\.A;', led)
    p1 = find(L, r'^}', tail)
    pair = [('contact law (Law::eval, inlined)', law, law), ('separation test', loop, sep - 1),
            ('contact ends (separated)', sep, tch - 1), ('touching: normal, inputs, force, torques', tch, led - 1),
            ('per-contact ledger', led, sto - 1), ('slot state store', sto, tail - 1),
            ('prologue, thread sums', 0, loop - 1), ('prologue, thread sums', tail, p1)]
    return pair, p1


def section_of(secs, line):
    for n, a, b in secs:
        if a == b and line == a:
            return n
    for n, a, b in secs:
        if a != b and a <= line <= b:
            return n
    return 'other'


class Lines:
    """Outermost source line (in a given file) of instruction addresses, through inlining (addr2line -i)."""

    def __init__(self, binary):
        self.binary, self.cache = binary, {}

    def outer(self, addrs, own_file):
        todo = sorted({a for a in addrs if a not in self.cache})
        if todo:
            out = subprocess.run(['addr2line', '-a', '-i', '-e', self.binary], capture_output=True, text=True,
                                 input='\n'.join(hex(a) for a in todo) + '\n').stdout
            cur = None
            for ln in out.splitlines():
                if ln.startswith('0x'):
                    cur = int(ln, 16)
                    self.cache[cur] = []
                else:
                    m = re.match(r'(.*):(\d+)', ln.split(' (discriminator')[0])
                    if m and cur is not None:
                        self.cache[cur].append((os.path.basename(m.group(1)), int(m.group(2))))
        # the outermost frame in own_file; in system_pairs.cpp the innermost (the lane kernel's own lines, not
        # the line of its SSE2 or AVX2 wrapper)
        res = {}
        for a in addrs:
            frames = self.cache.get(a, [])
            frames = frames if own_file == 'system_pairs.cpp' else list(reversed(frames))
            res[a] = next((l for f, l in frames if f == own_file), 0)
        return res


# the functions of the pair pass (system_pairs.cpp: the pass and its lane kernel's SSE2 and AVX2 builds)
PAIR_FNS = r'System::pair_pass<|pair_lanes_(sse2|avx2)<'


# ---- parts -------------------------------------------------------------------------------------------
PARTS = [  # (part, function-name pattern); costs of a function's OpenMP regions go with it
    ('neighbour rebuild', r'^gt::dem::System::rebuild\(\)$'),
    ('first half kick + drift', r'^gt::dem::System::step\(\) \[clone \._omp_fn'),
    ('pair pass', r'System::pair_pass<'),  # with the lane kernel pair_lanes_* it calls
    ('wall pass (incl. analytic queries)', r'System::wall_pass<'),
    ('gather', r'System::gather\('),
    ('force hooks', r'::(apply|prepare)\(gt::dem::ForceHookView'),
    ('second half kick + energies', r'System::kick\('),
    ('ledger reductions (finish_force_pass)', r'System::finish_force_pass\('),
    ('rigid bodies', r'RigidBodies::(finish|kick_drift)\('),
    ('contact conduction (b1-heat)', r'^(void )?gt::coupling::ContactConduction::(sync|step_t<[^>]*>)\('),
]


def callgrind_report(args):
    runs = [parse_callgrind(p) for p in args.files]
    cost, edges, calls, total = runs[0] if len(runs) == 1 else difference(runs[0], runs[1])
    inc, slf = collections.defaultdict(int), collections.defaultdict(int)
    for (fn, _, _, _), (s, c) in cost.items():
        inc[fn] += s + c
        slf[fn] += s

    def part(pat):
        v = 0
        for f in inc:
            if re.search(pat, f) and '[clone ._omp_fn' not in f:
                # without GOMP_parallel (the master's share of its regions), plus the regions, all threads
                v += inc[f] - edges.get((f, 'GOMP_parallel'), 0)
                v += sum(x for g, x in inc.items() if g.startswith(f + ' [clone ._omp_fn.'))
            elif re.search(pat, f) and pat.endswith(r'_omp_fn'):
                v += inc[f]
        return v

    ps = args.steps * args.particles
    rows = [(n, part(p)) for n, p in PARTS]
    rows.append(('libgomp', sum(v for f, v in slf.items() if re.match(r'(GOMP_|gomp_)', f))))
    rows.append(('other (step() serial, harness, I/O, setup)', total - sum(v for _, v in rows)))
    print(f'{total:,} Ir in all, {total / ps:.0f} Ir per particle-step ({args.steps} steps x {args.particles:g})\n')
    print('| part | Ir | share | Ir per particle-step |\n| --- | ---: | ---: | ---: |')
    for n, v in rows:
        print(f'| {n} | {v:,} | {100 * v / total:.2f} % | {v / ps:.1f} |')
    pair, wall, heat = sections(args.src)
    lines = Lines(args.bin)
    new = os.path.exists(os.path.join(args.src, 'dem/src/system_pairs.cpp'))
    pair_pat, pair_own = (PAIR_FNS, 'system_pairs.cpp') if new else (r'System::pair_pass<', 'system_forces.cpp')
    for title, pat, secs, own in (('pair pass', pair_pat, pair, pair_own),
                                  ('wall pass', r'System::wall_pass<', wall, 'system_forces.cpp'),
                                  ('contact conduction', r'ContactConduction::step_t<.*_omp_fn', heat,
                                   'contact_conduction.cpp')):
        items = [(k[3], v) for k, v in cost.items() if re.search(pat, k[0] or '')]
        if not items:
            continue
        where = lines.outer([a for a, _ in items], own)
        out, execs = collections.Counter(), collections.Counter()
        for a, (s, c) in items:
            sec = section_of(secs, where[a])
            out[sec] += s if sec == 'kernel call' else s + c  # the kernel's own lines are counted apart
            execs[sec] = max(execs[sec], s)  # the Ir of one instruction are its executions
        print(f'\n{title}, by section (most executions of one instruction: slot visits, touching contacts, ...):'
              '\n\n| section | Ir | share of all | executions |\n| --- | ---: | ---: | ---: |')
        for n, v in out.most_common():
            if v:
                print(f'| {n} | {v:,} | {100 * v / total:.2f} % | {execs[n]:,} |')
    q = sum(n for (f, c), n in calls.items() if 'wall_pass<' in (f or '') and 'query' in (c or ''))
    if q:
        qi = sum(e for (f, c), e in edges.items() if 'wall_pass<' in (f or '') and 'query' in (c or ''))
        print(f'\nanalytic queries from the wall pass: {q:,} calls, {qi:,} Ir, {qi / q:.0f} Ir per query')
    nr = sum(n for (f, c), n in calls.items() if c == 'gt::dem::System::rebuild()')
    print(f'rebuilds: {nr}')


def perf_report(args):
    out = subprocess.run(['perf', 'script', '-i', args.files[0], '-F', 'ip,sym,dso', '--show-mmap-events'],
                         capture_output=True, text=True).stdout
    base, n, total = None, collections.Counter(), 0
    addrs = collections.defaultdict(collections.Counter)
    exe = args.exe_name or os.path.basename(args.bin)
    for ln in out.splitlines():
        if 'PERF_RECORD_MMAP' in ln:
            m = re.search(r'\[(0x[0-9a-f]+)\((0x[0-9a-f]+)\) @ (0x[0-9a-f]+|\d+) .*\]: r-xp (\S+)', ln)
            if m and os.path.basename(m.group(4)) == exe:
                base = (int(m.group(1), 16), int(m.group(3), 0))
            continue
        m = re.match(r'\s*([0-9a-f]+)\s+(.*)\s+\((.*)\)\s*$', ln)
        if not m:
            continue
        total += 1
        ip, sym, dso = int(m.group(1), 16), re.sub(r'\+0x[0-9a-f]+$', '', m.group(2).strip()), m.group(3)
        mine = os.path.basename(dso) == exe
        n[sym if mine else f'[{os.path.basename(dso)}] {sym}'] += 1
        if mine and base and re.search(r'pair_pass|pair_lanes_|wall_pass', sym):
            addrs['wall' if 'wall_pass' in sym else 'pair'][ip - base[0] + base[1]] += 1

    def S(pat):
        return sum(v for k, v in n.items() if re.search(pat, k))

    rows = [('neighbour rebuild', S(r'System::rebuild|detail::permute|__introsort')),
            ('first half kick + drift', S(r'^gt::dem::System::step')),
            ('pair pass', S(r'pair_pass<|pair_lanes_')), ('wall pass (without the queries)', S(r'wall_pass<')),
            ('analytic screw geometry (+ libm)', S(r'ScrewBarrel|\[libm')), ('gather', S(r'System::gather')),
            ('force hooks', S(r'OutletZoneForce|::apply$')), ('second half kick + energies', S(r'System::kick')),
            ('ledger reductions (finish_force_pass)', S(r'finish_force_pass')),
            ('contact conduction', S(r'ContactConduction')), ('libgomp', S(r'libgomp')), ('kernel', S(r'kernel'))]
    rows.append(('other', total - sum(v for _, v in rows)))
    print(f'{total} task-clock samples\n\n| part | share of CPU time |\n| --- | ---: |')
    for k, v in rows:
        print(f'| {k} | {100 * v / total:.2f} % |')
    pair, wall, _ = sections(args.src)
    lines = Lines(args.bin)
    for which, secs in (('pair', pair), ('wall', wall)):
        if not addrs[which]:
            continue
        own = 'system_pairs.cpp' if which == 'pair' and os.path.exists(
            os.path.join(args.src, 'dem/src/system_pairs.cpp')) else 'system_forces.cpp'
        where = lines.outer(list(addrs[which]), own)
        c = collections.Counter()
        for a, k in addrs[which].items():
            c[section_of(secs, where[a])] += k
        print(f'\n{which} pass, by section:\n\n| section | share of CPU time |\n| --- | ---: |')
        for k, v in c.most_common():
            print(f'| {k} | {100 * v / total:.2f} % |')


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('tool', choices=['callgrind', 'perf'])
    ap.add_argument('files', nargs='+', help='callgrind: A.out [B.out]; perf: perf.data')
    ap.add_argument('--bin', required=True, help='the profiled binary (with line tables)')
    ap.add_argument('--src', default=SRC, help='source tree the binary was built from (default: this one)')
    ap.add_argument('--steps', type=int, default=1, help='callgrind: steps between A and B (or of the run)')
    ap.add_argument('--particles', type=float, default=1, help='callgrind: mean particles per step')
    ap.add_argument('--exe-name', help='perf: file name of the executable in the record (default: of --bin)')
    args = ap.parse_args()
    (callgrind_report if args.tool == 'callgrind' else perf_report)(args)


if __name__ == '__main__':
    sys.exit(main())
