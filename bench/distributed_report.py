#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Tables of bench/distributed.sh's runs, and the cluster model of docs/DISTRIBUTED.md.

Reads the results.json files in the given directory (written by `mpirun fuzzyq solve`), prints
markdown: the per-sweep costs for K = 1, 2, 4 on this machine, the halo for K up to 64, and the
modelled communication fraction on 10 GbE and 100 Gb/s InfiniBand for K = 2 to 64.
"""
import json
import math
import os
import platform
import sys

out = sys.argv[1]
MiB = 2**20


def load(name):
    with open(os.path.join(out, name, "results.json")) as f:
        return json.load(f)


def ranks(doc):
    return doc["distributed"]["variants"]["parallel"]["ranks"]


def cpu():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


print(f"Machine: {cpu()}, {os.cpu_count()} cores; Open MPI over shared memory.\n")

problems = {"nav": "navigation 41 x 41 x 21 x 21 (1.11 M states, 9 actions)",
            "mass": "point mass 3-D, 7^6 (117,649 states, 27 actions)"}
model_input = {}
for key, title in problems.items():
    single = load(f"{key}-single")["variants"]["parallel"]
    single_sweep = single["seconds"]["solve"] / single["iterations"]
    print(f"### {title}\n")
    print(f"One process without MPI (the single-process kernels): {1e3 * single_sweep:.1f} ms per "
          "sweep.\n")
    print("| K | threads/rank | sweep ms | compute ms | exchange ms | of which wait | allreduce ms "
          "| halo KiB/rank | messages/rank | ghost states | table + theta MiB/rank | peak RSS MiB/rank |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for k in (1, 2, 4):
        doc = load(f"{key}-k{k}")
        v = doc["variants"]["parallel"]
        n = v["iterations"]
        rs = ranks(doc)
        worst = lambda f: max(f(r) for r in rs)
        sweep = v["seconds"]["solve"] / n
        print(f"| {k} | {rs[0]['threads']} | {1e3 * sweep:.1f} "
              f"| {1e3 * worst(lambda r: r['seconds']['compute']) / n:.1f} "
              f"| {1e3 * worst(lambda r: r['seconds']['exchange']) / n:.2f} "
              f"| {1e3 * worst(lambda r: r['seconds']['wait']) / n:.2f} "
              f"| {1e3 * worst(lambda r: r['seconds']['reduce']) / n:.2f} "
              f"| {worst(lambda r: r['halo_bytes_per_sweep']) / 1024:.0f} "
              f"| {worst(lambda r: r['messages_per_sweep'])} "
              f"| {worst(lambda r: r['ghost_states'])} "
              f"| {worst(lambda r: r['table_bytes'] + r['theta_bytes']) / MiB:.0f} "
              f"| {worst(lambda r: r['peak_rss_bytes']) / MiB:.0f} |")
        if k == 1:
            r = rs[0]
            model_input[key] = {
                "rows": r["rows"],
                "row_seconds": r["seconds"]["compute"] / n / r["rows"] * r["threads"],
                "bytes_per_row": (r["table_bytes"] + r["theta_bytes"]) / r["rows"],
                "actions": doc["theta_cols"] if "theta_cols" in doc else None,
            }
    print()

print("### The halo for K = 2 to 64 (one sweep each, measured)\n")
print("| problem | K | own states (smallest block) | ghost states (most) | halo KiB per rank and "
      "sweep (most) | messages (most) | interior rows (least) |")
print("|---|---|---|---|---|---|---|")
halos = {}
for key in problems:
    for k in (2, 4, 8, 16, 32, 64):
        name = f"halo-{key}-k{k}"
        if not os.path.exists(os.path.join(out, name, "results.json")):
            continue
        rs = ranks(load(name))
        halos.setdefault(key, {})[k] = {
            "bytes": max(r["halo_bytes_per_sweep"] for r in rs),
            "messages": max(r["messages_per_sweep"] for r in rs),
            "interior": min(r["interior_rows"] / r["rows"] for r in rs),
        }
        print(f"| {key} | {k} | {min(r['states'] for r in rs)} | {max(r['ghost_states'] for r in rs)} "
              f"| {max(r['halo_bytes_per_sweep'] for r in rs) / 1024:.0f} "
              f"| {max(r['messages_per_sweep'] for r in rs)} "
              f"| {100 * min(r['interior_rows'] / r['rows'] for r in rs):.0f}% |")
print()

# The cluster model. A node computes its rows at the rate measured here per core, times its cores;
# the exchange costs one latency per message plus its bytes at the link's bandwidth (half the
# bytes each way: links are full duplex); the allreduce 2 log2 K latencies. Without overlap the
# fraction is comm / (compute + comm); with the interior rows overlapping the exchange, only what
# exceeds their compute is exposed.
networks = {"10 GbE": (1.25e9, 25e-6), "100 Gb/s InfiniBand": (12.5e9, 1.5e-6)}
cores_per_node = 32
print(f"### Modelled communication fraction per sweep ({cores_per_node}-core nodes at this "
      "machine's per-core rate)\n")
print("| problem | network | " + " | ".join(f"K={k}" for k in (2, 4, 8, 16, 32, 64)) + " |")
print("|---|---|" + "---|" * 6)
for key in problems:
    mi = model_input[key]
    for net, (bw, lat) in networks.items():
        cells = []
        for k in (2, 4, 8, 16, 32, 64):
            h = halos.get(key, {}).get(k) or halos[key][max(halos[key])]
            compute = mi["row_seconds"] * mi["rows"] / k / cores_per_node
            comm = h["messages"] * lat + h["bytes"] / 2 / bw + 2 * math.log2(k) * lat
            exposed = max(0.0, comm - h["interior"] * compute)
            cells.append(f"{100 * comm / (compute + comm):.0f}% / {100 * exposed / (compute + exposed):.0f}%")
        print(f"| {key} | {net} | " + " | ".join(cells) + " |")
print("\n(each cell: without overlap / with the interior rows overlapping the exchange)\n")

print("### The largest problem K nodes of 24 GiB hold\n")
print("Bytes per row measured at K = 1 (local table and two theta copies); 90% of each node's "
      "memory for them.\n")
print("| problem | bytes per row | K=1 | K=4 | K=16 | K=64 |")
print("|---|---|---|---|---|---|")
for key in problems:
    bpr = model_input[key]["bytes_per_row"]
    cells = []
    for k in (1, 4, 16, 64):
        rows = 0.9 * k * 24 * 2**30 / bpr
        cells.append(f"{rows / 1e6:.0f} M rows")
    print(f"| {key} | {bpr:.0f} | " + " | ".join(cells) + " |")
