"""Probes of issue 13, items 3-6 and 8: edited calibration files and session logs, a damaged
weights cache, checks that wait for the model, and hostile requests to ``heracles serve``;
and of issue 28, item 7: a calibration and a log edited consistently, their checks
recomputed (``--signatures-only`` runs only these, which load no model).

Each probe runs the command line of whichever ``heracles`` this interpreter imports in a
subprocess, on files made in a temporary folder, and prints one row: the probe, the exit
status or HTTP answer, the seconds it took and the message's last line. Only the standard
library is imported here, so the same file run with ``PYTHONPATH`` pointing at an older
checkout shows how that one behaved. Run it from a folder without a checkout in it, so that
``PYTHONPATH`` or the installed package decides which heracles is probed::

    cd /tmp && python /path/to/heracles_bench/tamper_probes.py [--cache | --cache-only]

``--cache`` adds the weights cache probes (a fresh cache, dequantised once: a minute or
more), ``--cache-only`` runs only those. The serve probes start ``heracles serve --port 0``
on 127.0.0.1 with the embedded model and stop it after; the calibration probes edit the
embedded model's shipped calibration (``tests/planner/fixtures/kitchen-paper-20.json``),
the log probes the city session the tests record (``python -m tests.tui.recorded``).
"""

from __future__ import annotations

import hashlib
import http.client
import importlib.util
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

_SPEC = importlib.util.find_spec("heracles_tui")
assert _SPEC is not None and _SPEC.origin is not None
TREE = Path(_SPEC.origin).parents[1]
"""The checkout whose heracles is probed (its tests/ provide the input files)."""
CALIBRATION = TREE / "tests" / "planner" / "fixtures" / "kitchen-paper-20.json"
HERACLES = [sys.executable, "-c", "from heracles_tui.cli import main; main()"]
RUN = ["run", "kitchen", "--mission", "apple_to_A", "--headless", "--world", "symbolic"]
TIMEOUT = 600.0


def _row(probe: str, outcome: str, seconds: float, message: str) -> None:
    print(f"| {probe} | {outcome} | {seconds:.1f} | {message[:300]} |", flush=True)


def _cli(probe: str, *args: str) -> None:
    """Run ``heracles ARGS`` and print its row."""
    _python(probe, HERACLES[1:] + list(args))


def _python(probe: str, args: list[str], env: dict[str, str] | None = None) -> None:
    """Run this Python with ``args`` and print the row: exit status, seconds, and the
    messages (heracles' own and warnings, then the last summary line)."""
    began = time.perf_counter()
    try:
        done = subprocess.run(
            [sys.executable, *args],
            capture_output=True,
            text=True,
            timeout=TIMEOUT,
            check=False,
            stdin=subprocess.DEVNULL,
            env=env,
        )
    except subprocess.TimeoutExpired:
        _row(probe, "no end", time.perf_counter() - began, f"still running after {TIMEOUT:g} s")
        return
    lines = [line.strip() for line in (done.stderr + done.stdout).splitlines() if line.strip()]
    notes = [line for line in lines if re.search(r"heracles: |Warning|warning|threshold", line)]
    last = [line for line in lines if re.search(r"threshold|Replay|Div|Mission", line)][-1:]
    shown = " / ".join(dict.fromkeys([*notes[-2:], *last])) or (lines or [""])[-1]
    _row(probe, f"exit {done.returncode}", time.perf_counter() - began, shown)


def _edited_json(source: Path, target: Path, **changes: object) -> Path:
    target.write_text(json.dumps({**json.loads(source.read_text()), **changes}))
    return target


def _edited_lines(source: Path, target: Path, edit: Callable[[list[str]], list[str]]) -> Path:
    target.write_text("\n".join(edit(source.read_text().splitlines())) + "\n")
    return target


def _valid_calibration(folder: Path) -> Path:
    """The shipped calibration with the template and kitchen digests of the heracles probed,
    so that only the probe's own edit is wrong in it (its scores are the recorded ones)."""
    digests = subprocess.run(
        [
            sys.executable,
            "-c",
            "from core.calibration import scenario_digest\n"
            "from core.prompt.builder import load_templates\n"
            "from core.scenario.loader import load\n"
            "print(load_templates().digest, scenario_digest(load('kitchen')))",
        ],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    return _edited_json(
        CALIBRATION, folder / "valid.json", templates=digests[0], scenario_digest=digests[1]
    )


def calibration_probes(folder: Path) -> None:
    """Item 3 and 6: edited calibration files and arguments a run could check at once."""
    valid = _valid_calibration(folder)
    q_bar = _edited_json(valid, folder / "q75.json", q_bar=7.5)
    plausible = _edited_json(valid, folder / "q05.json", q_bar=0.5, threshold=0.5)
    stale = _edited_json(valid, folder / "stale.json", model="another model")
    existing = folder / "existing.jsonl"
    existing.write_text("")
    log = str(folder / "run.jsonl")
    common = [*RUN, "--help-policy", "oracle"]
    _cli("for comparison: heracles --help (start-up only)", "--help")
    _cli("calibration q_bar: 7.5", *common, "--calibration", str(q_bar), "--log", log + "1")
    _cli("calibration q_bar: 0.5", *common, "--calibration", str(plausible), "--log", log + "2")
    _cli("calibration for another model", *common, "--calibration", str(stale))
    _cli("run --alpha 0", *common, "--alpha", "0", "--calibration", str(valid))
    _cli("run --log FILE that exists", *common, "--calibration", str(valid), "--log",
         str(existing))  # fmt: skip
    _cli("calibrate --alpha 0 --m 2", "calibrate", "kitchen", "--out", str(folder / "c.json"),
         "--alpha", "0", "--m", "2")  # fmt: skip


def log_probes(folder: Path) -> None:
    """Item 4: session logs edited after the run, replayed on their recorded scores."""
    recorded = folder / "session.jsonl"
    subprocess.run(
        [sys.executable, "-m", "tests.tui.recorded", str(recorded)],
        check=True,
        capture_output=True,
        cwd=TREE,
    )

    def header(old: str, new: str) -> Callable[[list[str]], list[str]]:
        return lambda lines: [lines[0].replace(old, new, 1), *lines[1:]]

    edits: dict[str, Callable[[list[str]], list[str]]] = {
        "header scenario edited": header('"scenario": "city"', '"scenario": "kitchen"'),
        "header alpha edited": header('"alpha": 0.1', '"alpha": 0.5'),
        "header help edited": header('"help": "operator"', '"help": "oracle"'),
        "line 30 deleted": lambda lines: lines[:29] + lines[30:],
        "lines 30 and 31 swapped": lambda lines: [*lines[:29], lines[30], lines[29], *lines[31:]],
        "older log without the chain": lambda lines: [
            re.sub(r', "signer": "[0-9a-f]{64}"', "", _LINE_TAIL.sub("}", line))
            .replace('"schema_version": 2', '"schema_version": 1')
            .replace('"schema_version": 3', '"schema_version": 1')
            for line in lines
        ],
    }
    for name, edit in edits.items():
        edited = _edited_lines(recorded, folder / f"{len(name)}.jsonl", edit)
        _cli(f"log: {name}", "replay", str(edited), "--recorded")


_LINE_TAIL = re.compile(r', "chain": "([0-9a-f]{64})"(, "signature": "[0-9a-f]{128}")?\}$')


def _rechained(lines: list[str]) -> list[str]:
    """A log's lines with the hash chain recomputed, as anyone can, over their content as it
    now is; each line keeps the signature it had, which no one can remake without the key."""
    tip, out = "", []
    for line in lines:
        found = _LINE_TAIL.search(line)
        assert found is not None, line
        body = line[: found.start()] + "}"
        tip = hashlib.sha256(tip.encode("ascii") + body.encode("utf-8")).hexdigest()
        out.append(f'{body[:-1]}, "chain": "{tip}"{found[2] or ""}}}')
    return out


def _floored(source: Path, target: Path, floor: float) -> Path:
    """The calibration in ``source`` with every score floored at ``floor`` and everything
    its checks recompute recomputed (by the probed heracles' own conformal module), in the
    layout heracles writes, its signature (if any) left in place."""
    script = (
        "import json, sys\n"
        "from core.conformal import calibrate, sequence_nonconformity\n"
        "record = json.loads(open(sys.argv[1]).read())\n"
        "floor = float(sys.argv[3])\n"
        "scores = [[max(g, floor) for g in s] for s in record['scores']]\n"
        "r = [sequence_nonconformity(s) for s in scores]\n"
        "again = calibrate(r, record['alpha'])\n"
        "record.update(scores=scores, nonconformity=r, q_bar=again.q_bar,\n"
        "              threshold=again.threshold)\n"
        "open(sys.argv[2], 'w').write(json.dumps(record, indent=1) + '\\n')\n"
    )
    subprocess.run([sys.executable, "-c", script, str(source), str(target), str(floor)], check=True)
    return target


def signature_probes(folder: Path) -> None:
    """Issue 28, item 7: a calibration floored and recomputed, a log rewritten with its chain
    recomputed. Both written first by the probed heracles (signed, if it signs), with a key
    of the probes' own (``XDG_CONFIG_HOME`` in the folder)."""
    os.environ["XDG_CONFIG_HOME"] = str(folder / "config")
    valid = _valid_calibration(folder)
    signed = folder / "signed.json"
    subprocess.run(
        [
            sys.executable,
            "-c",
            "import sys\nfrom pathlib import Path\n"
            "from core.calibration import CalibrationFile\n"
            "CalibrationFile.read(Path(sys.argv[1])).save(Path(sys.argv[2]))",
            str(valid),
            str(signed),
        ],
        check=True,
    )
    floored = _floored(signed, folder / "floored.json", 0.5)
    common = [*RUN, "--help-policy", "oracle", "--log", str(folder / "floored-run.jsonl")]
    _cli("calibration floored at 0.5, q_bar recomputed", *common, "--calibration", str(floored))
    recorded = folder / "signed-session.jsonl"
    subprocess.run(
        [sys.executable, "-m", "tests.tui.recorded", str(recorded)],
        check=True,
        capture_output=True,
        cwd=TREE,
    )

    def slower(lines: list[str]) -> list[str]:
        edited = [re.sub(r'"seconds": [0-9.e+-]+', '"seconds": 99.0', line) for line in lines]
        return _rechained(edited)

    def help_policy(lines: list[str]) -> list[str]:
        edited = [lines[0].replace('"help": "operator"', '"help": "oracle"', 1), *lines[1:]]
        return _rechained([line.replace('"who": "operator"', '"who": "oracle"') for line in edited])

    for name, edit in {"answer times": slower, "help policy and who answered": help_policy}.items():
        edited = _edited_lines(recorded, folder / f"rechained-{len(name)}.jsonl", edit)
        _cli(f"log: {name} edited, chain recomputed", "replay", str(edited), "--recorded")


def cache_probe(folder: Path) -> None:
    """Item 5: the weights cache's model.safetensors cut to half under its complete marker.

    Each start only loads the embedded model (in a fresh cache), as every command does
    first, and says where the weights came from."""
    env = {**os.environ, "XDG_CACHE_HOME": str(folder / "cache")}
    load = (
        "from core.llm.transformers_backend import TransformersBackend\n"
        "backend = TransformersBackend(threads=1)\n"
        "try:\n"
        "    backend.load()\n"
        "    print('Mission: loaded from', backend.origin)\n"
        "except Exception as error:\n"
        "    print('heracles: internal error', repr(error)[:200])\n"
    )
    command = ["-c", load]
    _python("cache: first start (dequantise)", command, env)
    (weights,) = (folder / "cache").rglob("model.safetensors")
    with weights.open("r+b") as handle:
        handle.truncate(weights.stat().st_size // 2)
    _python("cache: model.safetensors cut to half", command, env)
    _python("cache: the start after that", command, env)


def _http(
    port: int, method: str, body: bytes | None, path: str = "/v1/completions", wait: float = 30
) -> str:
    connection = http.client.HTTPConnection("127.0.0.1", port, timeout=wait)
    try:
        connection.request(method, path, body, {"Content-Type": "application/json"})
        response = connection.getresponse()
        text = response.read().decode(errors="replace")
        kind = "JSON" if text.startswith("{") else "HTML" if "<" in text[:20] else "text"
        return f"{response.status} {kind}: {' '.join(text.split())[:100]}"
    except TimeoutError:
        return f"no answer within {wait:g} s"
    except (ConnectionError, http.client.RemoteDisconnected) as error:
        return f"connection {type(error).__name__}"
    finally:
        connection.close()


def serve_probes() -> None:
    """Item 8: hostile requests and a burst of 50 clients against ``heracles serve``."""
    server = subprocess.Popen(
        [*HERACLES, "serve", "--port", "0", "--threads", "1"],
        stderr=subprocess.PIPE,
        stdout=subprocess.DEVNULL,
        text=True,
    )
    try:
        assert server.stderr is not None
        line = server.stderr.readline()
        found = re.search(r"http://127\.0\.0\.1:(\d+)/v1", line)
        if found is None:
            _row("serve", "did not start", 0.0, line.strip())
            return
        port = int(found[1])
        model = re.search(r" as '([^']+)'", line)
        model_id = model[1] if model else "heracles"
        good = {"model": model_id, "prompt": "Hello", "max_tokens": 0, "echo": True}
        probes: list[tuple[str, str, bytes | None, str]] = [
            ("lone surrogate", "POST", b'{"model": "%s", "prompt": "\\ud800"}' % model_id.encode(),
             "/v1/completions"),
            ("100,000-deep JSON", "POST", b"[" * 100_000 + b"]" * 100_000, "/v1/completions"),
            ("model gpt-4", "POST", json.dumps({**good, "model": "gpt-4"}).encode(),
             "/v1/completions"),
            ("GET /v1/completions", "GET", None, "/v1/completions"),
            ("PUT /v1/completions", "PUT", b"{}", "/v1/completions"),
        ]  # fmt: skip
        for name, method, body, path in probes:
            began = time.perf_counter()
            outcome = _http(port, method, body, path)
            _row(f"serve: {name}", outcome.split(":")[0], time.perf_counter() - began, outcome)
        sys.path.insert(0, str(Path(__file__).parent))
        from serve_load import load_test  # type: ignore[import-not-found,unused-ignore]

        began = time.perf_counter()
        figures = load_test(f"http://127.0.0.1:{port}/v1", model_id, requests=200, clients=50)
        _row("serve: 200 requests, 50 clients", "see below", time.perf_counter() - began, "")
        for text in figures.lines():
            print(f"    {text}")
        began = time.perf_counter()
        huge = json.dumps({**good, "prompt": "word " * 200_000}).encode()
        outcome = _http(port, "POST", huge)
        _row("serve: 1 MB prompt", outcome.split(":")[0], time.perf_counter() - began, outcome)
        began = time.perf_counter()
        outcome = _http(port, "POST", json.dumps(good).encode())
        _row(
            "serve: a small request after it",
            outcome.split(":")[0],
            time.perf_counter() - began,
            outcome,
        )
    finally:
        server.terminate()
        server.wait(30)


def main() -> None:
    """Every probe, one row each (Markdown)."""
    print("| probe | outcome | seconds | message |\n|---|---|---|---|")
    only_cache = "--cache-only" in sys.argv
    if "--signatures-only" in sys.argv:
        with tempfile.TemporaryDirectory(prefix="heracles-probes-") as folder:
            signature_probes(Path(folder))
        return
    with tempfile.TemporaryDirectory(prefix="heracles-probes-") as folder:
        if not only_cache:
            calibration_probes(Path(folder))
            log_probes(Path(folder))
            signature_probes(Path(folder))
        if only_cache or "--cache" in sys.argv:
            cache_probe(Path(folder))
    if not only_cache:
        serve_probes()


if __name__ == "__main__":
    main()
