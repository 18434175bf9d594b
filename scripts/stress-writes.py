#!/usr/bin/env python3
"""Kill -9 and concurrent builds into one output folder (issue 12, item 4).

    python3 scripts/stress-writes.py [BINARY] [RUNS]

BINARY defaults to target/debug/cutfold, RUNS to 50. Prints what it
measured and exits 1 if a check fails:
- after each kill -9: the set is either announced incomplete (no manifest)
  or matches its manifest; temporaries may be left;
- after the next full run in that folder: no temporary file, and the set
  matches its manifest;
- the same for RUNS kills right after the first file of the set is written;
- RUNS pairs of concurrent builds with different currents into one folder:
  the set matches its manifest and all files are from one run.
"""
import json, os, random, signal, subprocess, sys, tempfile, time, zlib

BIN = sys.argv[1] if len(sys.argv) > 1 else "target/debug/cutfold"
RUNS = int(sys.argv[2]) if len(sys.argv) > 2 else 50
random.seed(12)


def temporaries(d):
    return [n for n in os.listdir(d) if n.startswith(".")]


def verify(d, stem="oscillator"):
    """None if the set matches its manifest, else what differs."""
    try:
        m = json.load(open(os.path.join(d, stem + ".manifest.json")))
    except FileNotFoundError:
        return "no manifest"
    for f in m["files"]:
        b = open(os.path.join(d, f["name"]), "rb").read()
        if len(b) != f["bytes"] or "%08x" % zlib.crc32(b) != f["crc32"]:
            return f["name"] + " differs from the manifest"
    return None


def build(d, current, wait=True):
    args = [BIN, "build", "-o", d, "--set", "supply.current_a=%s" % current]
    p = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    if wait:
        assert p.wait() == 0, args
    return p


failures = []
with tempfile.TemporaryDirectory() as root:
    d = os.path.join(root, "out")
    build(d, "0.58")
    left_after_kill = mixed_after_kill = incomplete = left_after_next = 0
    for k in range(RUNS):
        p = build(d, random.choice(["0.58", "0.6", "0.62"]), wait=False)
        time.sleep(random.uniform(0.0, 0.35))
        p.send_signal(signal.SIGKILL)
        p.wait()
        t = temporaries(d)
        left_after_kill += bool(t)
        v = verify(d)
        if v == "no manifest":
            incomplete += 1
        elif v:
            mixed_after_kill += 1
            failures.append("kill %d: %s" % (k, v))
        build(d, "0.6")
        if temporaries(d) or verify(d):
            left_after_next += 1
            failures.append("after kill %d: %s %s" % (k, temporaries(d), verify(d)))
    # Kills in the middle of writing the set: after the first file.
    mid_mixed = mid_incomplete = mid_left_after_next = 0
    for k in range(RUNS):
        args = [BIN, "build", "-o", d, "--set", "supply.current_a=0.62"]
        p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        for line in p.stdout:
            if line.startswith("wrote "):
                break
        p.send_signal(signal.SIGKILL)
        p.wait()
        v = verify(d)
        if v == "no manifest":
            mid_incomplete += 1
        elif v:
            mid_mixed += 1
            failures.append("mid-set kill %d: %s" % (k, v))
        build(d, "0.6")
        if temporaries(d) or verify(d):
            mid_left_after_next += 1
            failures.append("after mid-set kill %d: %s %s" % (k, temporaries(d), verify(d)))
    print(f"{RUNS} kill -9 runs after the first file written: {mid_incomplete} announced incomplete "
          f"(no manifest), {mid_mixed} mixed under a manifest; after the next run: "
          f"{mid_left_after_next} with temporaries or a mixed set")
    print(f"{RUNS} kill -9 runs: {left_after_kill} left temporaries, {incomplete} left a set "
          f"without manifest (incomplete, announced), {mixed_after_kill} left a mixed set "
          f"under a manifest; after the next run: {left_after_next} with temporaries or a mixed set")
    mixed_pairs = 0
    for k in range(RUNS):
        a, b = build(d, "0.58", wait=False), build(d, "0.62", wait=False)
        assert a.wait() == 0 and b.wait() == 0
        v = verify(d)
        j = json.load(open(os.path.join(d, "oscillator.json")))
        svg = open(os.path.join(d, "oscillator.svg")).read()
        cur = j["period"]["current_a"]
        same = ('"current_a":%s' % cur) in svg.replace(" ", "")
        if v or not same or temporaries(d):
            mixed_pairs += 1
            failures.append("pair %d: %s, svg from the other run: %s" % (k, v, not same))
    print(f"{RUNS} concurrent pairs into one folder: {mixed_pairs} mixed sets")
for f in failures:
    print("FAIL", f)
sys.exit(1 if failures else 0)
