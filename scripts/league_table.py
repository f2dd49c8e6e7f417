#!/usr/bin/env python3
"""Plays a set of matches over several seeds and prints the mean score of each pairing.

Every match is `huddle run --json` (the release build: about 4 s a legged match), so the table
is as deterministic as the matches are. Give several binaries to compare builds side by side
(e.g. a base commit's release build in a second build folder):

  scripts/league_table.py --bin before=../base/build/release/huddle \\
      --bin after=build/release/huddle --seeds 1-10

Without --pair it plays the shipped set: plays/cmpack_legged.play against
plays/clockwork_orange_2001.play in both orders, then every playbook of plays/ against
clockwork_orange_2001 (a playbook of another TEAM size, which cannot meet it, against itself).
--pair HOME:AWAY (repeatable) plays those instead. --cache DIR keeps every match's metrics (by
binary path, playbooks, profile and seed), so that an interrupted table resumes; clear it
after rebuilding a binary in place. --share ROLE:ACTION adds, per team, the
share of the role's time spent in that action (e.g. AttackWithBall:shoot).

Columns per binary: mean home goals, mean away goals, mean goal difference (home - away), and
the number of matches each side scored in. Run from the repository root.
"""

import argparse
import concurrent.futures
import json
import pathlib
import re
import subprocess
import sys


def team_size(playbook):
    match = re.search(r"^\s*TEAM\s+(\d+)", pathlib.Path(playbook).read_text(), re.MULTILINE)
    return int(match.group(1)) if match else 4  # the language's default TEAM


def shipped_pairs():
    cmpack, co = "plays/cmpack_legged.play", "plays/clockwork_orange_2001.play"
    pairs = [(cmpack, co), (co, cmpack)]
    for playbook in sorted(str(p) for p in pathlib.Path("plays").glob("*.play")):
        if playbook in (cmpack, co):
            continue
        pairs.append((playbook, co) if team_size(playbook) == team_size(co) else (playbook,
                                                                                   playbook))
    return pairs


def parse_seeds(text):
    seeds = []
    for part in text.split(","):
        low, _, high = part.partition("-")
        seeds.extend(range(int(low), int(high or low) + 1))
    return seeds


def play(binary, home, away, profile, seed, cache):
    """The match's metrics; with a cache folder, read from or kept in it (one file a match)."""
    path = None
    if cache:
        name = f"{pathlib.Path(binary).resolve()}-{home}-{away}-{profile}-{seed}"
        path = pathlib.Path(cache) / (re.sub(r"[^A-Za-z0-9_.-]", "_", name) + ".json")
        if path.exists():
            return json.loads(path.read_text())
        path.parent.mkdir(parents=True, exist_ok=True)
    command = [binary, "run", "--home", home, "--away", away, "--profile", profile, "--seed",
               str(seed), "--json"]
    result = subprocess.run(command, capture_output=True, text=True, check=True)
    if path:
        path.write_text(result.stdout)
    return json.loads(result.stdout)


def share(runs, team, role, action):
    """The share of the role's time, pooled over the matches, spent in the action (or None)."""
    entries = [m["teams"][team]["time_per_action"].get(role) for m in runs]
    seconds = sum(e["seconds"] for e in entries if e)
    if seconds <= 0:
        return None
    return sum(e["actions"].get(action, 0.0) for e in entries if e) / seconds


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bin", action="append", default=[], metavar="LABEL=PATH",
                        help="a huddle binary (repeatable); default build/release/huddle")
    parser.add_argument("--pair", action="append", default=[], metavar="HOME:AWAY")
    parser.add_argument("--profile", default="legged")
    parser.add_argument("--seeds", default="1-10")
    parser.add_argument("--share", action="append", default=[], metavar="ROLE:ACTION")
    parser.add_argument("-j", "--jobs", type=int, default=2)
    parser.add_argument("--cache", metavar="DIR",
                        help="keep each match's metrics here and reuse them (same binary path)")
    args = parser.parse_args()

    binaries = [tuple(b.split("=", 1)) for b in args.bin] or [("now", "build/release/huddle")]
    pairs = [tuple(p.split(":", 1)) for p in args.pair] or shipped_pairs()
    seeds = parse_seeds(args.seeds)
    shares = [tuple(s.split(":", 1)) for s in args.share]

    jobs = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for label, binary in binaries:
            for home, away in pairs:
                for seed in seeds:
                    jobs[(label, home, away, seed)] = pool.submit(play, binary, home, away,
                                                                  args.profile, seed,
                                                                  args.cache)
        results = {key: job.result() for key, job in jobs.items()}

    print(f"profile {args.profile}, seeds {args.seeds}")
    header = f"{'home':<32} {'away':<32}"
    for label, _ in binaries:
        header += f" | {label + ': home':>10} {'away':>5} {'diff':>6} {'scored':>7}"
        for role, action in shares:
            header += f" {role + ' ' + action + ' h/a':>32}"
    print(header)
    for home, away in pairs:
        line = f"{pathlib.Path(home).stem:<32} {pathlib.Path(away).stem:<32}"
        for label, _ in binaries:
            runs = [results[(label, home, away, seed)] for seed in seeds]
            goals = [[m["score"][t] for m in runs] for t in (0, 1)]
            mean = [sum(g) / len(g) for g in goals]
            scored = [sum(1 for x in g if x > 0) for g in goals]
            line += (f" | {mean[0]:>10.1f} {mean[1]:>5.1f} {mean[0] - mean[1]:>+6.1f}"
                     f" {scored[0]:>3}/{scored[1]:<3}")
            for role, action in shares:
                parts = []
                for team in (0, 1):
                    value = share(runs, team, role, action)
                    parts.append("-" if value is None else f"{100 * value:.1f}%")
                line += f" {' / '.join(parts):>32}"
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
