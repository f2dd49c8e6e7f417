#!/usr/bin/env python3
"""Fills a Markdown template with the figures of experiments' results.json files.

  scripts/results_md.py docs/results.md.in RESULTS_DIR > docs/results.md

scripts/results.sh runs it after playing the experiments; nothing in docs/results.md is typed
by hand but the template's prose. RESULTS_DIR holds one folder per experiment (its name), each
with the results.json `huddle experiment` writes (docs/experiments.md, "results.json"). The
template's directives, each alone on its line:

  @table EXPERIMENT MEASURE      per configuration: n, mean, the interval, std, min, max
  @tests EXPERIMENT MEASURE [PATTERN]
                                 Student's and Welch's two-tailed tests between every pair
                                 (with PATTERN, the rest of the line: only the pairs whose
                                 "FIRST vs SECOND" it matches, a Python regular expression)
  @weights EXPERIMENT            an adaptive home team's mean weight per play after the
                                 first and the last match of its trials, and how many trials
                                 ended with each play heaviest, per configuration
  @shares EXPERIMENT MEASURE     a breakdown's shares per configuration (names never used
                                 left out)
  @endings EXPERIMENT            how the trials ended, per configuration
  @grid EXPERIMENT MEASURE       a two-axis sweep's means: one table per value of the other
                                 parameters (rows: the first axis, columns: the second)
  @about EXPERIMENT              the experiment's title, trials, seed and confidence

and, anywhere in a line, {{EXPERIMENT | CONFIGURATION | MEASURE | FIELD}} for one figure (FIELD:
n, mean, stddev, ci_low, ci_high, min, max; for a breakdown, share:NAME). Needs Python 3 only.
"""
import json
import pathlib
import re
import sys


def fmt(value, digits=2):
    if value is None:
        return "-"
    if isinstance(value, int):
        return str(value)
    return f"{value:.{digits}f}"


def p_value(p):
    if p is None:
        return "-"
    return "< 0.0001" if p < 0.0001 else f"{p:.4f}"


class Results:
    def __init__(self, folder):
        self.folder = pathlib.Path(folder)
        self.cache = {}

    def get(self, name):
        if name not in self.cache:
            path = self.folder / name / "results.json"
            if not path.exists():
                sys.exit(f"results_md.py: no {path}: run `huddle experiment` for `{name}` first")
            self.cache[name] = json.loads(path.read_text())
        return self.cache[name]

    def measure(self, name, measure):
        for m in self.get(name)["measures"]:
            if m["name"] == measure:
                return m
        sys.exit(f"results_md.py: `{name}` has no measure `{measure}`")


def table(results, name, measure):
    m = results.measure(name, measure)
    level = round(100 * results.get(name)["experiment"]["confidence"])
    unit = f" ({m['unit']})" if m["unit"] else ""
    rows = [f"| configuration | n | missing | mean{unit} | {level} % interval | std | min | max |",
            "|---|---:|---:|---:|---|---:|---:|---:|"]
    for c in m["configurations"]:
        interval = ("-" if c.get("ci_low") is None
                    else f"[{fmt(c['ci_low'])}, {fmt(c['ci_high'])}]")
        rows.append(f"| {c['configuration']} | {c['n']} | {c['missing']} | {fmt(c.get('mean'))} "
                    f"| {interval} | {fmt(c.get('stddev'))} | {fmt(c.get('min'))} "
                    f"| {fmt(c.get('max'))} |")
    return rows


def tests(results, name, measure, pattern=None):
    m = results.measure(name, measure)
    rows = ["| pair | Student t | df | p | Welch t | df | p |", "|---|---:|---:|---:|---:|---:|---:|"]
    for t in m.get("tests", []):
        if pattern and not re.fullmatch(pattern, f"{t['first']} vs {t['second']}"):
            continue
        s, w = t["student"], t["welch"]
        rows.append(f"| {t['first']} vs {t['second']} | {fmt(s['t'], 3)} | {fmt(s['df'], 0)} "
                    f"| {p_value(s['p'])} | {fmt(w['t'], 3)} | {fmt(w['df'], 1)} "
                    f"| {p_value(w['p'])} |")
    return rows


def weights(results, name):
    rows = ["| configuration | trials | after match 1 | after the last match "
            "| trials ending with each play heaviest |",
            "|---|---:|---|---|---|"]
    for w in results.get(name).get("weights", []):
        plays, by_match = w["plays"], w["mean_by_match"]
        def at(k):
            return ", ".join(f"{p} {v:.2f}" for p, v in zip(plays, by_match[k]))
        heaviest = ", ".join(f"{p} {n}" for p, n in zip(plays, w.get("heaviest_at_end", [])))
        rows.append(f"| {w['configuration']} | {w['trials']} | {at(0)} | "
                    f"{at(len(by_match) - 1)} (match {len(by_match)}) | {heaviest} |")
    return rows


def shares(results, name, measure):
    m = results.measure(name, measure)
    names = []
    for c in m["configurations"]:
        for s in c["shares"]:
            if s["total"] > 0 and s["name"] not in names:
                names.append(s["name"])
    rows = ["| configuration | " + " | ".join(names) + " |",
            "|---|" + "---:|" * len(names)]
    for c in m["configurations"]:
        by_name = {s["name"]: s["share"] for s in c["shares"]}
        cells = [f"{100 * by_name.get(n, 0):.1f} %" for n in names]
        rows.append(f"| {c['configuration']} | " + " | ".join(cells) + " |")
    return rows


def endings(results, name):
    data = results.get(name)["endings"]
    kinds = []
    for e in data:
        for k in e["counts"]:
            if k not in kinds:
                kinds.append(k)
    rows = ["| configuration | trials | " + " | ".join(kinds) + " |",
            "|---|---:|" + "---:|" * len(kinds)]
    for e in data:
        rows.append(f"| {e['configuration']} | {e['trials']} | " +
                    " | ".join(str(e["counts"].get(k, 0)) for k in kinds) + " |")
    return rows


def grid(results, name, measure):
    experiment = results.get(name)["experiment"]
    axes = experiment["sweep_axes"]
    if len(axes) < 2:
        sys.exit(f"results_md.py: `{name}` sweeps fewer than two axes")
    x_axis, y_axis = axes[0], axes[1]
    means = {c["configuration"]: c.get("mean") for c in results.measure(name, measure)["configurations"]}
    groups = {}
    for c in experiment["configurations"]:
        params = c["parameters"]
        group = c["name"].split(" ")[0]
        groups.setdefault(group, {})[(params[x_axis], params[y_axis])] = means.get(c["name"])
    rows = []
    for group, cells in groups.items():
        xs = list(dict.fromkeys(x for x, _ in cells))
        ys = list(dict.fromkeys(y for _, y in cells))
        rows += [f"**{group}** ({x_axis} down, {y_axis} across)", "",
                 f"| {x_axis} \\ {y_axis} | " + " | ".join(ys) + " |", "|---|" + "---:|" * len(ys)]
        for x in xs:
            rows.append(f"| {x} | " + " | ".join(fmt(cells.get((x, y))) for y in ys) + " |")
        rows.append("")
    return rows[:-1]


def about(results, name):
    e = results.get(name)["experiment"]
    return [f"*{e['title']}*: {len(e['configurations'])} configurations x {e['trials']} trials, "
            f"seed {e['seed']}, intervals at {round(100 * e['confidence'])} %."]


def figure(results, match):
    name, configuration, measure, field = (part.strip() for part in match.group(1).split("|"))
    for c in results.measure(name, measure)["configurations"]:
        if c["configuration"] != configuration:
            continue
        if field.startswith("share:"):
            for s in c["shares"]:
                if s["name"] == field[len("share:"):]:
                    return f"{100 * s['share']:.1f} %"
            sys.exit(f"results_md.py: `{name}` `{measure}` has no `{field}`")
        return fmt(c.get(field))
    sys.exit(f"results_md.py: `{name}` has no configuration `{configuration}`")


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: scripts/results_md.py TEMPLATE RESULTS_DIR")
    template = pathlib.Path(sys.argv[1]).read_text()
    results = Results(sys.argv[2])
    out = []
    directives = {"@table": table, "@tests": tests, "@shares": shares, "@grid": grid}
    for line in template.splitlines():
        words = line.split()
        if words and words[0] in directives and len(words) == 3:
            out += directives[words[0]](results, words[1], words[2])
        elif words and words[0] == "@tests" and len(words) > 3:
            pattern = line.split(None, 3)[3].strip()
            out += tests(results, words[1], words[2], pattern)
        elif words and words[0] == "@weights" and len(words) == 2:
            out += weights(results, words[1])
        elif words and words[0] == "@endings" and len(words) == 2:
            out += endings(results, words[1])
        elif words and words[0] == "@about" and len(words) == 2:
            out += about(results, words[1])
        else:
            out.append(re.sub(r"\{\{([^}]*)\}\}", lambda m: figure(results, m), line))
    sys.stdout.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
