#!/usr/bin/python3
"""Times a whole command (process start-up included) over several runs.

Usage: whole_process.py [--runs N] [--warmup W] [--json OUT] -- COMMAND [ARG ...]

Each run is one child process, started with posix_spawn and reaped with wait4: wall time is a
monotonic clock read around the two calls, CPU time (user + system) and peak resident memory
(ru_maxrss) are the kernel's accounting of that child alone. The command's output is discarded;
a run that exits non-zero stops the script (exit 1). Prints one line and, with --json, writes
{"command", "runs", "wall_s": {min, median, max}, "cpu_s": {...}, "peak_rss_MB": {...}}.
"""
import argparse
import json
import os
import statistics
import sys
import time


def run_once(argv):
    devnull = os.open(os.devnull, os.O_RDWR)
    try:
        actions = [(os.POSIX_SPAWN_DUP2, devnull, 0), (os.POSIX_SPAWN_DUP2, devnull, 1),
                   (os.POSIX_SPAWN_DUP2, devnull, 2)]
        start = time.perf_counter()
        pid = os.posix_spawnp(argv[0], argv, os.environ, file_actions=actions)
        _, status, usage = os.wait4(pid, 0)
        wall = time.perf_counter() - start
    finally:
        os.close(devnull)
    code = os.waitstatus_to_exitcode(status)
    if code != 0:
        sys.exit(f"whole_process.py: {' '.join(argv)} exited with {code}")
    return wall, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024.0  # KiB -> MiB


def summary(values):
    return {"min": min(values), "median": statistics.median(values), "max": max(values)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--warmup", type=int, default=1)
    parser.add_argument("--json")
    parser.add_argument("command", nargs=argparse.REMAINDER)
    args = parser.parse_args()
    argv = args.command[1:] if args.command[:1] == ["--"] else args.command
    if not argv or args.runs < 1:
        parser.error("a command and --runs >= 1 are needed")
    for _ in range(args.warmup):
        run_once(argv)
    walls, cpus, peaks = zip(*(run_once(argv) for _ in range(args.runs)))
    result = {"command": argv, "runs": args.runs, "wall_s": summary(walls),
              "cpu_s": summary(cpus), "peak_rss_MB": summary(peaks)}
    print(f"{' '.join(os.path.basename(a) if i == 0 else a for i, a in enumerate(argv))}: "
          f"wall min {result['wall_s']['min'] * 1e3:.1f} ms, median "
          f"{result['wall_s']['median'] * 1e3:.1f} ms; cpu median "
          f"{result['cpu_s']['median'] * 1e3:.1f} ms; peak RSS median "
          f"{result['peak_rss_MB']['median']:.1f} MB ({args.runs} runs)")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=1)


if __name__ == "__main__":
    main()
