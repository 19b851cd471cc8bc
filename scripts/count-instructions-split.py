#!/usr/bin/env python3
# scripts/count-instructions --split: one timed pass's instructions, branch misses, L1d and L2
# misses per ray, split by the case of the traversal loop (core/bvh/traversal.h) they run in
# and the function inlined there, through the loop's own pieces in core/bvh/traverse/ (node
# tests, leaf boxes, curve tests; "its own code" is the loop's bookkeeping). From callgrind's per-instruction costs (--dump-instr=yes) and objdump's
# inline chains of the uncounted traversal loops, which only timed passes run.
#   count-instructions-split.py CALLGRIND_FILE BINARY RAYS TRAVERSAL_H
import collections, functools, re, subprocess, sys
cg, binary, rays, source = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
# The uncounted traversal loops (Count = false), one ray at a time or rays in turn: every timed
# pass runs in them, nothing else does.
ranges = []
for line in subprocess.run(["nm", "-S", binary], capture_output=True, text=True, check=True).stdout.splitlines():
    f = line.split()
    if len(f) == 4 and re.search(r"(traverse_as|traverse_in_turn)ILi\d+ELb0E", f[3]):
        ranges.append((int(f[0], 16), int(f[0], 16) + int(f[1], 16)))
if not ranges:
    sys.exit("count-instructions: no traverse_as symbols in " + binary)
# Which case of the loop a line of traversal.h belongs to.
bounds = []
for n, text in enumerate(open(source), 1):
    m = re.search(r"case NodeType::(\w+):", text)
    if m:
        bounds.append((n, m.group(1) + " node" if m.group(1) != "leaf" else "leaf"))
    elif re.search(r"^\s*default:", text):
        bounds.append((n, "dispatch"))
    elif "order_children(" in text or "stack.put(" in text:
        bounds.append((n, "order, push, pop"))
    elif "prefetch_node(found.ref" in text:
        bounds.append((n, "push: prefetch"))
    elif "needs_frame(found.ref" in text or "static bool needs_frame(" in text:
        bounds.append((n, "push: frames"))
    elif "(Ahead) ctx.prefetch_node" in text:
        bounds.append((n, "in turn: prefetch"))
    elif "bool start(" in text or "class RayWalk" in text:
        bounds.append((n, "setup"))
    elif "found.n = 0;" in text or "while (walk." in text:
        bounds.append((n, "dispatch"))
    elif "void traverse_in_turn(" in text:
        bounds.append((n, "in turn: slots"))
def case_of(line):
    name = "setup"
    for start, what in bounds:
        if line >= start:
            name = what
    return name
@functools.lru_cache(maxsize=None)
def demangle(symbol):
    """The function's name without namespace hb, return type, template arguments or parameters."""
    name = subprocess.run(["c++filt", symbol], capture_output=True, text=True).stdout.strip()
    while re.search(r"<[^<>]*>", name):
        name = re.sub(r"<[^<>]*>", "", name)
    name = re.sub(r"\(.*", "", name).split()[-1]
    return name.replace("hb::", "")
# The loop's pieces (core/bvh/traverse/): split by what they call, so that a node visit's
# cost shows as its node test and a leaf's as its boxes and curve tests.
LOOP_HELPERS = ("detail::visit_aabb", "detail::visit_quant", "detail::visit_quant_obb", "detail::visit_obb",
                "detail::found_quant_children", "detail::LeafTest::operator")
def is_walk(f):
    """A frame of the loop itself: traverse_as, traverse_in_turn or the walk they step."""
    return bool(f) and ("traverse_as" in f or "traverse_in_turn" in f or "RayWalk" in f)
def in_loop(f):
    return is_walk(f) or (bool(f) and demangle(f) in LOOP_HELPERS)
callee_of = {}
for lo, hi in ranges:
    out = subprocess.run(["objdump", "-d", "-l", "--inlines", "--no-show-raw-insn", f"--start-address={lo:#x}",
                          f"--stop-address={hi:#x}", binary], capture_output=True, text=True, check=True).stdout
    # objdump prints an instruction's location line only when it changes, and
    # its "inlined by" lines again whenever its chain does: a chain that
    # follows an instruction restarts from the last location.
    frames, func, after_instruction = [], None, False
    for line in out.splitlines():
        m = re.match(r"^\s+([0-9a-f]+):\t", line)
        if m:
            after_instruction = True
            # frames: (function, location) innermost first. The case is the line of the
            # innermost frame of the loop itself (or of a lambda in it); the callee is the
            # frame inlined into the innermost frame of the loop or its pieces.
            k = next((i for i, (f, _) in enumerate(frames) if is_walk(f)), None)
            if k is None:
                callee_of[int(m.group(1), 16)] = ("?", "")
            else:
                line_no = int(frames[k][1].rsplit(":", 1)[1].split()[0])
                j = next(i for i, (f, _) in enumerate(frames) if in_loop(f))
                callee = demangle(frames[j - 1][0]) if j > 0 and frames[j - 1][0] else ""
                callee_of[int(m.group(1), 16)] = (case_of(line_no), callee)
            continue
        m = re.match(r"^(\S+)\(\):$", line)
        if m:
            func = m.group(1)
            continue
        m = re.match(r"^inlined by (\S+) \((\S+)\)", line)
        if m:
            if after_instruction:
                frames = frames[:1]
            frames.append((m.group(2), m.group(1)))
        elif line.startswith("/"):
            frames = [(func, line.strip())]
        after_instruction = False
events, positions, costs, last, skip = [], 1, {}, 0, False
for line in open(cg):
    if line.startswith("events:"):
        events = line.split()[1:]
        continue
    if line.startswith("positions:"):
        positions = len(line.split()) - 1  # instr [line]
        if line.split()[1] != "instr":
            sys.exit("count-instructions: callgrind ran without --dump-instr=yes")
        continue
    if line.startswith("calls="):
        skip = True
        continue
    if not line or not (line[0] in "+-*" or line[0].isdigit()):
        continue
    parts = line.split()
    a = parts[0]
    addr = int(a, 16) if a.startswith("0x") else last + int(a[1:], 0) if a[0] == "+" else \
        last - int(a[1:], 0) if a[0] == "-" else last if a == "*" else None
    if addr is None:
        continue
    if skip:  # a call's inclusive cost: the callee's, not this instruction's
        skip = False
        continue
    last = addr
    if addr in callee_of:
        v = [int(x) for x in parts[positions:]] + [0] * (len(events) - len(parts[positions:]))
        costs[addr] = [x + y for x, y in zip(costs.get(addr, [0] * len(v)), v)]
idx = {e: i for i, e in enumerate(events)}
total = collections.Counter()
split = collections.defaultdict(collections.Counter)
for addr, v in costs.items():
    key = callee_of[addr]
    for name, cols in (("instructions", ["Ir"]), ("branch misses", ["Bcm", "Bim"]), ("L1d misses", ["D1mr", "D1mw"]),
                       ("L2 misses", ["DLmr", "DLmw"])):
        n = sum(v[idx[c]] for c in cols if c in idx)
        split[key][name] += n
        total[name] += n
print(f"{'case':18s} {'inlined function':32s} {'instructions':>12s} {'branch misses':>13s} {'L1d misses':>10s} "
      f"{'L2 misses':>9s}  (per ray)")
for key, c in sorted(split.items(), key=lambda kv: -kv[1]["instructions"]):
    if c["instructions"] / rays < 5:
        continue
    print(f"{key[0]:18s} {key[1] or '(its own code)':32s} {c['instructions'] / rays:12,.0f} {c['branch misses'] / rays:13.1f} "
          f"{c['L1d misses'] / rays:10.1f} {c['L2 misses'] / rays:9.1f}")
print(f"{'all':18s} {'':32s} {total['instructions'] / rays:12,.0f} {total['branch misses'] / rays:13.1f} "
      f"{total['L1d misses'] / rays:10.1f} {total['L2 misses'] / rays:9.1f}")
