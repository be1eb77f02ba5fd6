#!/usr/bin/env python3
"""Splice fresh `peribeam bench` results into docs/benchmarks.md (python3 stdlib only).

usage: bench_doc.py DOC RESULTS_DIR LADDER...

For each LADDER name (e.g. ibeam), RESULTS_DIR/LADDER/ladder.md replaces the text between the
markers `<!-- bench:LADDER -->` and `<!-- /bench:LADDER -->` in DOC. Before that, the new
ladder.json is compared with the previous measurement kept in docs/bench/LADDER.json (total time
ratio and error change of every model in both), and the comparison replaces the block
`<!-- bench:changes -->`; then the new ladder.json and its PNGs are copied to docs/bench/. The block
`<!-- bench:machine -->` gets `lscpu`'s summary and the load average. Prose outside the markers is
left alone: reread it after a regeneration.
"""
import json
import os
import re
import shutil
import subprocess
import sys


def replace_block(text, name, content):
    pattern = re.compile(r"(<!-- bench:%s -->\n).*?(<!-- /bench:%s -->)" % (re.escape(name), re.escape(name)), re.S)
    if not pattern.search(text):
        sys.exit("bench_doc.py: no markers <!-- bench:%s --> ... <!-- /bench:%s --> in the document" % (name, name))
    return pattern.sub(lambda m: m.group(1) + content.rstrip("\n") + "\n" + m.group(2), text)


def machine():
    keep = ("Architecture", "Model name", "CPU(s)", "Thread(s) per core", "Core(s) per socket", "CPU MHz",
            "L2 cache", "L3 cache", "Hypervisor vendor")
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
        lines = [l for l in out.splitlines() if l.split(":")[0].strip() in keep]
    except (OSError, subprocess.CalledProcessError):
        lines = ["(lscpu not available)"]
    with open("/proc/loadavg") as f:
        load = f.read().split()[:3]
    mem = ""
    with open("/proc/meminfo") as f:
        for l in f:
            if l.startswith("MemTotal"):
                mem = "%.1f GiB" % (int(l.split()[1]) / 1048576)
    return ("```\n" + "\n".join(l.strip() for l in lines) + "\nMemory: " + mem + "\nLoad average when the doc was written: "
            + " ".join(load) + "\n```\n")


def changes(name, new, old):
    if old is None:
        return "- `%s`: first measurement (%s).\n" % (name, new["date"])
    before = {m["name"]: m for m in old["models"] if m.get("status") == "ok"}
    rows = []
    for m in new["models"]:
        o = before.get(m["name"])
        if m.get("status") != "ok" or o is None:
            continue
        t_new, t_old = m["stages_seconds"]["total"], o["stages_seconds"]["total"]
        e_new, e_old = m.get("max_error"), o.get("max_error")
        err = "-" if e_new is None or e_old is None else "%.3g %% → %.3g %%" % (100 * e_old, 100 * e_new)
        rows.append("| %s | %.3g → %.3g s (×%.2f) | %s | %.2f → %.2f |" % (
            m["name"], t_old, t_new, t_new / t_old if t_old > 0 else float("nan"), err,
            o.get("load_at_start", -1), m.get("load_at_start", -1)))
    added = [m["name"] for m in new["models"] if m["name"] not in before]
    text = "- `%s`: %s → %s.%s\n" % (name, old["date"], new["date"],
                                      " New models: " + ", ".join(added) + "." if added else "")
    if rows:
        text += "\n| model | total time | max error | load at start |\n|---|---|---|---|\n" + "\n".join(rows) + "\n\n"
    return text


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    doc, results, ladders = sys.argv[1], sys.argv[2], sys.argv[3:]
    keep_dir = os.path.join(os.path.dirname(doc), "bench")
    os.makedirs(keep_dir, exist_ok=True)
    with open(doc) as f:
        text = f.read()
    change_text = ""
    for name in ladders:
        src = os.path.join(results, name)
        with open(os.path.join(src, "ladder.md")) as f:
            table = f.read()
        with open(os.path.join(src, "ladder.json")) as f:
            new = json.load(f)
        kept = os.path.join(keep_dir, name + ".json")
        old = None
        if os.path.exists(kept):
            with open(kept) as f:
                old = json.load(f)
        change_text += changes(name, new, old)
        for png in ("pareto.png", "scaling.png"):
            if os.path.exists(os.path.join(src, png)):
                shutil.copyfile(os.path.join(src, png), os.path.join(keep_dir, "%s_%s" % (name, png)))
                table += "\n![%s %s](bench/%s_%s)\n" % (name, png[:-4], name, png)
        shutil.copyfile(os.path.join(src, "ladder.json"), kept)
        text = replace_block(text, name, table)
    text = replace_block(text, "changes", change_text)
    text = replace_block(text, "machine", machine())
    tmp = doc + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, doc)
    print("updated %s (%s)" % (doc, ", ".join(ladders)))


if __name__ == "__main__":
    main()
