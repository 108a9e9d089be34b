"""Throughput of decision scoring through a completions server, by worker count.

A decision here is one kitchen prompt scored over the kitchen's 17 options, one request per
option (as the OpenAI back end scores, up to ``concurrency`` of them at once); ``workers``
decisions are scored at once, as ``heracles bench paper --workers`` scores missions. The
prompts are short and distinct, so nothing is cached; the figures are decisions and option
requests per second of wall time.

``python -m heracles_bench.serve_throughput http://127.0.0.1:8000/v1 --server-model heracles
--decisions 16 --workers 1 4 16``; the server needs ``--queue`` of at least workers times the
concurrency (8), or it answers 503 (docs/reliability.md, "Past one machine").
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

from core.llm.openai_backend import DEFAULT_CONCURRENCY, OpenAICompletionsBackend
from core.scenario.loader import load
from core.world.decisions import decisions

OBJECTS = ("apple", "coke can", "water bottle", "pen", "tin can", "sponge", "cup", "book")
PLACES = ("location A", "location B", "the table", "the counter")


@dataclass(frozen=True, slots=True)
class Throughput:
    """One worker count's figures."""

    workers: int
    decisions: int
    requests: int
    seconds: float


def prompts(count: int) -> list[str]:
    """``count`` distinct short kitchen prompts."""
    return [
        f"The robot is in the kitchen. Task: deliver the {OBJECTS[i % len(OBJECTS)]} to "
        f"{PLACES[i // len(OBJECTS) % len(PLACES)]} (request {i}). Next, the robot will"
        for i in range(count)
    ]


def measure(
    url: str, server_model: str, count: int, workers: int, *, concurrency: int
) -> Throughput:
    """Score ``count`` decisions, ``workers`` at once."""
    options = [" " + d.text for d in decisions(load("kitchen"))]
    remote = OpenAICompletionsBackend(url, server_model, timeout=600.0, concurrency=concurrency)
    remote.load()
    probe = remote.requests_sent
    start = time.perf_counter()
    with ThreadPoolExecutor(workers) as pool:
        scores = list(pool.map(lambda p: remote.score(p, options), prompts(count)))
    seconds = time.perf_counter() - start
    return Throughput(workers, len(scores), remote.requests_sent - probe, seconds)


def main() -> None:
    """Print decisions and requests per second at each worker count."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("url")
    parser.add_argument("--server-model", default="heracles")
    parser.add_argument("--decisions", type=int, default=16)
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 4, 16])
    parser.add_argument("--concurrency", type=int, default=DEFAULT_CONCURRENCY)
    args = parser.parse_args()
    print("| workers | decisions | requests | seconds | decisions/s | requests/s |")
    print("|---|---|---|---|---|---|")
    for workers in args.workers:
        t = measure(
            args.url, args.server_model, args.decisions, workers, concurrency=args.concurrency
        )
        print(
            f"| {t.workers} | {t.decisions} | {t.requests} | {t.seconds:.1f} | "
            f"{t.decisions / t.seconds:.2f} | {t.requests / t.seconds:.1f} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
