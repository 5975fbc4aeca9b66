"""Progress bars for long stages: tqdm when it is installed, otherwise a small
built-in printer on stderr; nothing at all when disabled (``--quiet``, tests)."""

from __future__ import annotations

import sys
import time

__all__ = ["progress"]


class _Silent:
    def update(self, n: int = 1, status: str = "") -> None:
        pass

    def close(self) -> None:
        pass


class _Printer:
    """``[stage] 3/6 sun_planet/sun`` rewritten in place on a terminal; one line at
    the start and one at the end otherwise (logs stay short)."""

    def __init__(self, total: int, desc: str, stream):
        self.total, self.desc, self.stream = total, desc, stream
        self.n, self.t0 = 0, time.perf_counter()
        self.tty = getattr(stream, "isatty", lambda: False)()
        if not self.tty:
            print(f"[{desc}] {total} unit(s) ...", file=stream, flush=True)

    def update(self, n: int = 1, status: str = "") -> None:
        self.n += n
        if self.tty:
            print(
                f"\r[{self.desc}] {self.n}/{self.total} {status:<40.40}",
                end="",
                file=self.stream,
                flush=True,
            )

    def close(self) -> None:
        msg = f"[{self.desc}] {self.n}/{self.total} done in {time.perf_counter() - self.t0:.1f} s"
        print(f"\r{msg:<60}" if self.tty else msg, file=self.stream, flush=True)


class _Tqdm:
    def __init__(self, total: int, desc: str):
        from tqdm import tqdm

        self.bar = tqdm(total=total, desc=desc, unit="unit", leave=True)

    def update(self, n: int = 1, status: str = "") -> None:
        if status:
            self.bar.set_postfix_str(status, refresh=False)
        self.bar.update(n)

    def close(self) -> None:
        self.bar.close()


def progress(total: int, desc: str, enabled: bool = True, stream=None):
    """A bar with ``update(n, status)`` and ``close()``."""
    if not enabled or total == 0:
        return _Silent()
    try:
        import tqdm  # noqa: F401
    except ImportError:
        return _Printer(total, desc, stream or sys.stderr)
    return _Tqdm(total, desc)
