#!/usr/bin/env python3
"""Size and stack budget of a firmware image: prints text/data/bss (arm-none-eabi-size) and the
worst static stack depth from GCC's call graph (-fcallgraph-info=su: one .ci file per object),
and exits 1 when the image is over its flash, RAM or stack budget or links malloc (no heap).

The worst stack is the deepest path from the entry points (reset_handler, and each interrupt
handler on top of it: an interrupt can come at the deepest point) through our own functions.
An indirect call (a virtual one) is counted as the deepest function that is ever called
indirectly or, lacking that information, as the deepest function of all: an upper bound.
Library functions (newlib, libgcc's soft double) carry no .su data and count as their caller's
frame only; the firmware's painted-stack high-water mark (console: stack_used_bytes) is the
measured figure that includes them."""
import argparse, glob, os, re, subprocess, sys

NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
BYTES = re.compile(r"(\d+) bytes \((static|dynamic[^)]*)\)")
ENTRIES = ["reset_handler"]
# Interrupt priority levels, highest first: a handler can be preempted by one of a higher level,
# so the worst case stacks the deepest handler of every level.
INTERRUPT_LEVELS = [["systick_handler", "fault_handler"],
                    ["link_uart_handler", "console_uart_handler"]]


def read_graph(dirs):
    """Frames and calls keyed by GCC's node titles: the symbol, or "file:symbol" for a function
    local to its unit (consistent between a unit's nodes and edges)."""
    frame, calls, labels, unbounded = {}, {}, {}, set()
    for d in dirs:
        for path in glob.glob(os.path.join(d, "**", "*.ci"), recursive=True):
            text = open(path, errors="replace").read()
            for title, label in NODE.findall(text):
                labels.setdefault(title, label.split("\\n")[0])
                m = BYTES.search(label)
                if m:
                    frame[title] = max(frame.get(title, 0), int(m.group(1)))
                    if m.group(2) != "static":
                        unbounded.add(title)
            for src, dst in EDGE.findall(text):
                calls.setdefault(src, set()).add(dst)
    return frame, calls, labels, unbounded


def worst(frame, calls, labels):
    # What an indirect call can reach: the virtual functions, and the static constructors that
    # the reset handler calls through .init_array.
    indirect = [t for t in frame if labels.get(t, "").startswith("virtual ")
                or t.split(":")[-1].startswith("_GLOBAL__sub_I")]
    memo, on_path = {}, set()

    def depth(t):
        if t in memo:
            return memo[t]
        if t in on_path:
            raise RecursionError(labels.get(t, t))
        on_path.add(t)
        best, best_path = 0, []
        for callee in calls.get(t, ()):
            for c in indirect if callee == "__indirect_call" else [callee]:
                if c in on_path:
                    continue
                d, p = depth(c)
                if d > best:
                    best, best_path = d, p
        on_path.discard(t)
        memo[t] = (frame.get(t, 0) + best, [t] + best_path)
        return memo[t]

    base, path = max((depth(n) for n in ENTRIES if n in frame), default=(0, []))
    def short(t):
        return labels.get(t, t).split("(")[0].split(" ")[-1]

    total, names = base, [short(t) for t in path]
    for level in INTERRUPT_LEVELS:
        irq, irq_path = max((depth(n) for n in level if n in frame), default=(0, []))
        # The hardware stacks 26 words (the basic frame and the FPU context) on entry.
        total += irq + 26 * 4
        names += ["(interrupt)"] + [short(t) for t in irq_path]
    return total, names


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--elf", required=True)
    ap.add_argument("--map", required=True)
    ap.add_argument("--callgraph-dir", nargs="+", required=True)
    ap.add_argument("--flash", type=int, required=True)
    ap.add_argument("--ram", type=int, required=True)
    ap.add_argument("--stack", type=int, required=True)
    ap.add_argument("--report", required=True)
    a = ap.parse_args()
    size = subprocess.run(["arm-none-eabi-size", "-A", a.elf], check=True, capture_output=True,
                          text=True).stdout
    sec = {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\.\S+)\s+(\d+)", size, re.M)}
    text = sec.get(".text", 0) + sec.get(".ARM.exidx", 0)
    data, bss = sec.get(".data", 0), sec.get(".bss", 0)
    frame, calls, labels, unbounded = read_graph(a.callgraph_dir)
    try:
        stack, path = worst(frame, calls, labels)
    except RecursionError as e:
        stack, path = -1, ["recursion through " + str(e)]
    malloc = re.search(r"^\s*\.text\.(_?malloc|_malloc_r)\s", open(a.map).read(), re.M)
    name = os.path.join(os.path.basename(os.path.dirname(a.elf)), os.path.basename(a.elf))
    lines = [
        f"{name}: flash {text + data} of {a.flash} bytes (text {text}, data {data}); "
        f"RAM {data + bss + a.stack} of {a.ram} bytes (data {data}, bss {bss}, stack {a.stack})",
        f"{name}: worst static stack {stack} of {a.stack} bytes: {' > '.join(path)}",
    ]
    errors = []
    if text + data > a.flash:
        errors.append(f"flash {text + data} bytes over the budget of {a.flash}")
    if data + bss + a.stack > a.ram:
        errors.append(f"RAM {data + bss + a.stack} bytes over the budget of {a.ram}")
    if stack < 0 or stack > a.stack:
        errors.append(f"worst static stack {stack} bytes over the stack of {a.stack}")
    if unbounded:
        errors.append("dynamic stack frames (alloca/VLA): " + ", ".join(sorted(unbounded)))
    if malloc:
        errors.append("malloc is linked (the firmware has no heap): see " + a.map)
    lines += [f"{name}: ERROR: {e}" for e in errors]
    open(a.report, "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
