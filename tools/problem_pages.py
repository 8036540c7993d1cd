#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Writes the problems' pages from what tools/problems.sh computed: docs/problems/<name>.md (the
problem file's own header comment, its settings, iteration counts, times, evaluation and figures),
docs/figures/<name>/*.png and the index docs/PROBLEMS.md. Every number comes from the results.

    /usr/bin/python3 tools/problem_pages.py PROBLEMS_DIR RESULTS_DIR DOCS_DIR
"""
import json
import os
import shutil
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "bench"))
import iteration_table  # noqa: E402

FIGURES = ["policy", "trajectories", "partition", "convergence"]


def header_comment(path):
    lines = []
    for line in open(path):
        if not line.startswith("#"):
            break
        lines.append(line[1:].strip())
    return " ".join(lines)


def grid_text(doc):
    sizes = " x ".join(str(len(c)) for c in doc["centers"])
    periodic = [n for n, p in zip(doc["state_names"], doc["periods"]) if p is not None]
    return sizes + (f" (periodic: {', '.join(periodic)})" if periodic else "")


def actions_text(doc):
    return " x ".join("{" + ", ".join(f"{v:g}" for v in vals) + "}" for vals in doc["action_values"])


def noise_levels(name, fig_dir):
    """The noise study's section (tools/noise_study.py), when its results are in fig_dir."""
    path = os.path.join(fig_dir, "noise-levels.json")
    if not os.path.exists(path):
        return []
    d = json.load(open(path))
    lines = ["## The noise level", "",
             "The problem solved for each standard deviation of its disturbance, and two policies "
             f"run on that noisy system from a {d['starts_grid'].replace(',', ' x ')} grid of starts, "
             f"{d['runs_per_start']} runs a start, the same draws for both (seed {d['seed']}): the "
             "one solved for that noise (the expectation over its nodes in every backup) and the "
             "one solved for none:", "",
             "```sh",
             f"/usr/bin/python3 tools/noise_study.py --fuzzyq build/tools/fuzzyq/fuzzyq "
             f"--problem-file problems/{d['problem_file']} --out docs/figures/{name}",
             "```", "",
             "| std | nodes | serial sweeps | return, solved for this noise | "
             "return, solved for no noise |",
             "|---|---|---|---|---|"]
    for r in d["levels"]:
        lines.append(f"| {r['std']:g} | {r['nodes']} | {r['iterations']} | "
                     f"{r['mean_return']:.3f} +- {r['mean_return_standard_error']:.3f} | "
                     f"{r['nominal_policy_mean_return']:.3f} +- "
                     f"{r['nominal_policy_standard_error']:.3f} |")
    lines += ["", f"![noise levels](../figures/{name}/noise-levels.png)", ""]
    return lines


def page(name, file, res, out_docs):
    doc = json.load(open(os.path.join(res, "results.json")))
    matlab = json.load(open(os.path.join(res, "matlab", "results.json")))["variants"]["serial"]
    ev = json.load(open(os.path.join(res, "evaluation.json")))
    par, ser = doc["variants"]["parallel"], doc["variants"]["serial"]
    fig_dir = os.path.join(out_docs, "figures", name)
    os.makedirs(fig_dir, exist_ok=True)
    for f in FIGURES:
        shutil.copyfile(os.path.join(res, "figures", f + ".png"), os.path.join(fig_dir, f + ".png"))
    units = [f"{n} [{u}]" if u else n for n, u in zip(doc["state_names"], doc["state_units"])]
    lines = [f"# {name}", "", header_comment(file), "",
             "```sh",
             f"fuzzyq solve --problem-file problems/{name}.toml --out results/{name}",
             f"fuzzyq evaluate --solution results/{name}",
             f"fuzzyq plot --solution results/{name}",
             "```", "",
             "| | |", "|---|---|",
             f"| model | `{doc['model']['name']}` |",
             f"| state | {', '.join(units)} |",
             f"| centers | {grid_text(doc)} = {doc['theta_shape'][0]} states |",
             f"| actions | {actions_text(doc)} = {doc['theta_shape'][1]} |",
             f"| gamma, delta | {doc['gamma']:g}, {doc['delta']:g} |",
             f"| compile | {doc['compile']['rows']} rows in {doc['compile']['seconds']:.3f} s "
             f"({doc['compile']['layout']} layout) |", "",
             "| variant | iterations | final delta | bound on the error | solve seconds |",
             "|---|---|---|---|---|"]
    for label, v in [("parallel (Jacobi)", par), ("serial, row order (c)", ser),
                     ("serial, toolbox order (matlab)", matlab)]:
        lines.append(f"| {label} | {v['iterations']} | {v['final_delta']:.3g} | {v['bound']:.3g} | "
                     f"{v['seconds']['solve']:.4f} |")
    starts = ev["policies"]["crisp"]["summary"]["starts"]
    runs = ev.get("runs_per_start", 1)
    drawn = (f"; a model with disturbances: {runs} runs a start drawing them from their "
             f"distributions, seed {ev['seed']}, each mean with its standard error"
             if runs > 1 else "")
    lines += ["", f"Evaluation from {starts} starts (`fuzzyq evaluate`, horizon "
              f"{ev['policies']['crisp']['horizon_steps']} steps for precision {ev['epsilon']:g}"
              f"{drawn}):", "",
              "| policy | mean return | min | max | reach the goal | end in a terminal state |",
              "|---|---|---|---|---|---|"]
    for kind in ("crisp", "interpolated"):
        s = ev["policies"][kind]["summary"]
        goal = f"{100 * s['fraction_reaching_goal']:.1f}%" if s["has_goal"] else "no goal set"
        mean = f"{s['mean_return']:.4g}" + (
            f" +- {s['mean_return_standard_error']:.2g}" if runs > 1 else "")
        lines.append(f"| {kind} | {mean} | {s['min_return']:.4g} | "
                     f"{s['max_return']:.4g} | {goal} | {100 * s['fraction_terminated']:.1f}% |")
    lines += [""]
    for f in FIGURES:
        lines.append(f"![{f}](../figures/{name}/{f}.png)")
        lines.append("")
    lines += noise_levels(name, fig_dir)
    with open(os.path.join(out_docs, "problems", name + ".md"), "w") as out:
        out.write("\n".join(lines))
    return doc, par, ser, matlab, ev


def main():
    problems, results, docs = sys.argv[1:4]
    os.makedirs(os.path.join(docs, "problems"), exist_ok=True)
    rows = []
    for file in sorted(os.listdir(problems)):
        if not file.endswith(".toml"):
            continue
        name = file[:-5]
        doc, par, ser, matlab, ev = page(name, os.path.join(problems, file),
                                         os.path.join(results, name), docs)
        interp = ev["policies"]["interpolated"]["summary"]
        goal = f"{100 * interp['fraction_reaching_goal']:.0f}%" if interp["has_goal"] else "-"
        rows.append(f"| [{name}](problems/{name}.md) | {grid_text(doc)} | {doc['theta_shape'][1]} | "
                    f"{doc['gamma']:g} / {doc['delta']:g} | {par['iterations']} / {ser['iterations']} / "
                    f"{matlab['iterations']} | {par['seconds']['solve']:.3f} / "
                    f"{ser['seconds']['solve']:.3f} | {interp['mean_return']:.4g} | {goal} |")
    stochastic = [name for name in sorted(f[:-5] for f in os.listdir(problems) if f.endswith(".toml"))
                  if json.load(open(os.path.join(results, name, "results.json")))["compile"]
                  .get("samples", 1) > 1]
    iterations = json.load(open(os.path.join(results, "iterations.json")))["benchmarks"]
    text = ["# The shipped problems", "",
            "Every problem file in `problems/`, solved on its own grid and settings by "
            "`tools/problems.sh`, which also writes each page below and its figures. "
            "Iterations are parallel / serial in row order (c) / serial in the toolbox's order "
            "(matlab); seconds are the sweeps only; the return and the goal column are the "
            "interpolated policy's over a grid of starts.", "",
            "| problem | centers | actions | gamma / delta | iterations | solve s (par / ser) | "
            "mean return | reach the goal |",
            "|---|---|---|---|---|---|---|---|"] + rows + [
            "", "## Stochastic problems", "",
            "A problem with disturbances (`[[noise]]`, docs/PROBLEM_FILES.md) is solved with the "
            "expectation over their quadrature nodes in every backup, and evaluated over runs that "
            "draw them from their distributions (its return is then a mean over 20 runs a start, "
            "its trajectories a band over runs): " +
            ", ".join(f"[{n}](problems/{n}.md)" for n in stochastic) +
            ". Each page shows how the policy and the return change with the noise level "
            "(`tools/noise_study.py`).", "",
            "## Parallel against serial over gamma and delta", "",
            "On the built-in problems' own grids (`build/bench/fuzzyq_bench_iterations "
            "--benchmark_out=it.json && /usr/bin/python3 bench/iteration_table.py it.json`):", "",
            iteration_table.table(iterations), ""]
    with open(os.path.join(docs, "PROBLEMS.md"), "w") as out:
        out.write("\n".join(text))


if __name__ == "__main__":
    main()
