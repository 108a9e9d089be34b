"""Native prints never reach the real stdout/stderr while captured, and are kept for a log.

Each case runs in a subprocess whose real stdout and stderr are pipes, so the test sees
exactly what a terminal would have seen.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap


def _run(body: str) -> subprocess.CompletedProcess[str]:
    script = "from core.simulation.quiet import native_output_captured, terminal_reserved\n"
    script += textwrap.dedent(body)
    return subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, check=False, timeout=60
    )


def test_raw_descriptor_writes_are_captured_and_returned() -> None:
    result = _run(
        """
        import os
        with native_output_captured() as out:
            os.write(1, b"to fd one\\n")
            os.write(2, b"to fd two\\n")
        print(repr(out.text))
        """
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == repr("to fd one\nto fd two\n")
    assert result.stderr == ""


def test_buffered_c_printf_is_flushed_into_the_capture() -> None:
    result = _run(
        """
        import ctypes
        libc = ctypes.CDLL(None)
        with native_output_captured() as out:
            libc.printf(b"from printf\\n")
        print(repr(out.text))
        """
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == repr("from printf\n")
    assert result.stderr == ""


def test_pybullet_banner_and_connect_stay_off_the_terminal() -> None:
    result = _run(
        """
        with native_output_captured() as out:
            import pybullet
            client = pybullet.connect(pybullet.DIRECT)
            pybullet.disconnect(client)
        print("pybullet" in out.text)
        """
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout == "True\n"
    assert result.stderr == ""


def test_nested_blocks_each_get_their_own_output_and_restore_at_the_end() -> None:
    result = _run(
        """
        import os
        with native_output_captured() as outer:
            os.write(1, b"a")
            with native_output_captured() as inner:
                os.write(1, b"b")
            os.write(2, b"c")
        os.write(1, b"visible\\n")
        print(outer.text, inner.text)
        """
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout == "visible\nabc b\n"


def test_the_descriptors_are_restored_after_an_exception() -> None:
    result = _run(
        """
        import os
        try:
            with native_output_captured():
                raise RuntimeError("boom")
        except RuntimeError:
            pass
        os.write(1, b"back\\n")
        """
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout == "back\n"


def test_terminal_reserved_keeps_python_streams_and_hides_native_ones() -> None:
    result = _run(
        """
        import os, sys, ctypes
        with terminal_reserved() as out:
            sys.__stderr__.write("ui frame\\n")
            print("python print")
            os.write(1, b"native one\\n")
            os.write(2, b"native two\\n")
            ctypes.CDLL(None).printf(b"native printf\\n")
        print(repr(out.text))
        """
    )
    assert result.returncode == 0, result.stderr
    assert result.stderr == "ui frame\n"
    lines = result.stdout.splitlines()
    assert lines == ["python print", repr("native one\nnative two\nnative printf\n")]


def test_overlapping_blocks_in_threads_share_the_capture_and_restore_the_terminal() -> None:
    result = _run(
        """
        import os, threading
        barrier = threading.Barrier(4)
        texts = []
        def work(i):
            with native_output_captured() as out:
                barrier.wait()
                os.write(1, b"x")
                barrier.wait()
            texts.append(out.text)
        pool = [threading.Thread(target=work, args=(i,)) for i in range(4)]
        for t in pool: t.start()
        for t in pool: t.join()
        os.write(1, b"after\\n")
        print(texts)
        """
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout == "after\n['xxxx', 'xxxx', 'xxxx', 'xxxx']\n"
