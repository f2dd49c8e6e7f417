#!/usr/bin/env python3
"""Clockwork Orange 2001 against 2002 on the middle-size field, over a range of seeds, for one or
more builds of `huddle` side by side: the figures Spaan et al. report (their Table 3, the mean
time between role changes) and how consistent each team's strategy is.

  scripts/clockwork_table.py [--seeds 1-10] [--home FILE] [--away FILE]
                             LABEL=PATH/TO/huddle [LABEL=PATH ...]

For each build and seed it runs
  huddle run --profile midsize --home plays/clockwork_orange_2001.play
             --away plays/clockwork_orange_2002.play --seed N --json --log FILE
(default radio: 50 ms latency, no loss; --home and --away swap in variants of the two files,
e.g. to try a predicate's HOLD) and prints, per team, over the seeds:
  agreement     the share of the time of play in which the team's field players all ran the same
                play (docs/log.md, "Strategy agreement"), computed here from the log, so that a
                build older than the metric is measured the same way
  between       mean +- sample std of the time between role changes, pooled over the seeds'
                intervals (each seed's count, mean and std from --json, combined exactly)
  flips         the share of role changes that came with a change of play (reason `selected`,
                `no-longer-applicable`, `forbidden`, `forced`), from the log
  reversals     the share of the role changes after a change that undid it within 2 s of play
                (`oscillation_share`, pooled)
and the 2002 team's share of the time of play per play, and the total score. Needs Python 3 only.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HOME = "plays/clockwork_orange_2001.play"
AWAY = "plays/clockwork_orange_2002.play"
GOALKEEPER = 1  # the middle-size league's fixed goalkeeper, left out of the team's strategy
PLAY_REASONS = {"selected", "no-longer-applicable", "forbidden", "forced"}


def seeds_of(text):
    first, _, last = text.partition("-")
    return range(int(first), int(last or first) + 1)


def from_log(path):
    """Per team: [agreed s, fielded s] and [role changes with a play change, role changes]."""
    agreement = [[0.0, 0.0], [0.0, 0.0]]
    changes = [[0, 0], [0, 0]]
    last_role = {}
    states = []
    end = None
    with open(path) as f:
        for line in f:
            record = json.loads(line)
            kind = record["type"]
            if kind == "state":
                states.append(record)
            elif kind == "end":
                end = record["t"]
            elif kind == "event" and record["event"] == "role_change":
                key = (record["team"], record["number"])
                to = record["to"]
                if to is None:
                    continue  # off the field: not a change (docs/log.md)
                if key in last_role and last_role[key] != to:
                    changes[record["team"]][1] += 1
                    if record["reason"] in PLAY_REASONS:
                        changes[record["team"]][0] += 1
                last_role[key] = to
    for i, state in enumerate(states):
        until = states[i + 1]["t"] if i + 1 < len(states) else end
        if state["phase"] != "playing" or until is None or until <= state["t"]:
            continue
        dt = until - state["t"]
        for team in (0, 1):
            plays = {r["play"] for r in state["robots"]
                     if r["team"] == team and r["active"] and r["number"] != GOALKEEPER}
            if plays:
                agreement[team][1] += dt
                if len(plays) == 1:
                    agreement[team][0] += dt
    return agreement, changes


def pooled(summaries):
    """Combines (count, mean, sample std) of disjoint sets into those of their union."""
    n = sum(c for c, _, _ in summaries)
    if n == 0:
        return 0, 0.0, 0.0
    mean = sum(c * m for c, m, _ in summaries) / n
    squares = sum((c - 1) * s * s + c * (m - mean) ** 2 for c, m, s in summaries if c > 0)
    return n, mean, math.sqrt(squares / (n - 1)) if n > 1 else 0.0


def measure(binary, seeds, home, away, scratch):
    teams = [{"agreed": 0.0, "fielded": 0.0, "flips": 0, "changes": 0, "between": [],
              "osc": 0.0, "osc_count": 0, "plays": {}, "played": 0.0} for _ in (0, 1)]
    score = [0, 0]
    for seed in seeds:
        log = os.path.join(scratch, f"seed{seed}.jsonl")
        out = subprocess.run(
            [binary, "run", "--profile", "midsize", "--home", home, "--away", away,
             "--seed", str(seed), "--json", "--log", log],
            cwd=ROOT, check=True, capture_output=True, text=True).stdout
        metrics = json.loads(out)
        agreement, changes = from_log(log)
        os.remove(log)
        for t, team in enumerate(metrics["teams"]):
            acc = teams[t]
            acc["agreed"] += agreement[t][0]
            acc["fielded"] += agreement[t][1]
            acc["flips"] += changes[t][0]
            acc["changes"] += changes[t][1]
            b = team["between_role_changes"]
            acc["between"].append((b["count"], b["mean"], b["stddev"]))
            acc["osc"] += team["oscillation_share"] * b["count"]
            acc["osc_count"] += b["count"]
            acc["played"] += metrics["played_seconds"]
            for play, seconds in team["time_per_play"].items():
                acc["plays"][play] = acc["plays"].get(play, 0.0) + seconds
            if "strategy_agreement" in team and agreement[t][1] > 0:
                # The build's own metric must say what the log says.
                mine = agreement[t][0] / agreement[t][1]
                if abs(team["strategy_agreement"] - mine) > 0.001:
                    sys.exit(f"seed {seed}: strategy_agreement {team['strategy_agreement']} "
                             f"but the log gives {mine:.4f}")
        score[0] += metrics["score"][0]
        score[1] += metrics["score"][1]
    return teams, score


def percent(part, whole):
    return f"{100.0 * part / whole:5.1f} %" if whole > 0 else "    -  "


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", default="1-10", help="a seed or a range, e.g. 1-10")
    parser.add_argument("--home", default=os.path.join(ROOT, HOME), help="the 2001 playbook")
    parser.add_argument("--away", default=os.path.join(ROOT, AWAY), help="the 2002 playbook")
    parser.add_argument("builds", nargs="+", metavar="LABEL=HUDDLE")
    args = parser.parse_args()
    seeds = seeds_of(args.seeds)
    results = []
    with tempfile.TemporaryDirectory() as scratch:
        for build in args.builds:
            label, _, binary = build.partition("=")
            results.append((label, *measure(os.path.abspath(binary), seeds,
                                                  os.path.abspath(args.home),
                                                  os.path.abspath(args.away), scratch)))

    home, away = (os.path.relpath(path, ROOT) for path in (args.home, args.away))
    print(f"{home} (home) against {away} (away), midsize, seeds {args.seeds}")
    names = ("2001", "2002")
    rows = [("agreement", lambda t: percent(t["agreed"], t["fielded"])),
            ("between role changes", lambda t: "{1:.2f} +- {2:.2f} s (n {0})".format(
                *pooled(t["between"]))),
            ("role changes from play flips", lambda t: percent(t["flips"], t["changes"])),
            ("reversed within 2 s", lambda t: percent(t["osc"], t["osc_count"]))]
    header = f"{'':34}" + "".join(f"{label + ' ' + n:>26}" for label, _, _ in results
                                  for n in names)
    print(header)
    for title, cell in rows:
        print(f"{title:34}" + "".join(f"{cell(t):>26}" for _, teams, _ in results
                                      for t in teams))
    plays = list(results[0][1][1]["plays"])
    for play in plays:
        print(f"{'2002 time in ' + play:34}" + "".join(
            f"{'':>26}{percent(teams[1]['plays'].get(play, 0), teams[1]['played']):>26}"
            for _, teams, _ in results))
    print(f"{'goals (2001 - 2002)':34}" + "".join(
        f"{str(score[0]) + ' - ' + str(score[1]):>52}" for _, _, score in results))


if __name__ == "__main__":
    main()
