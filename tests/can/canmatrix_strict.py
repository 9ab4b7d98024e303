"""Loading a DBC with Debian's python3-canmatrix so that any complaint counts: warnings and errors
canmatrix logs while loading, and what it prints (it prints "error with line no" for lines it
cannot parse), are returned as problems. Shared by the canmatrix checks in this folder.

Importing canmatrix.formats logs one warning per optional format whose Python module Debian does
not ship (arxml, xlsx, ...): that is about the installation, not about a DBC, so it is silenced.
"""
import contextlib
import io
import logging

logging.disable(logging.WARNING)
import canmatrix  # noqa: E402,F401
import canmatrix.formats  # noqa: E402
logging.disable(logging.NOTSET)


class _Collect(logging.Handler):
    def __init__(self):
        super().__init__(logging.WARNING)
        self.records = []

    def emit(self, record):
        self.records.append(record)


def load_dbc(path):
    """(database, problems): problems is empty when canmatrix loaded `path` without a word."""
    collect = _Collect()
    root = logging.getLogger()
    root.addHandler(collect)
    old_level = root.level
    root.setLevel(logging.WARNING)
    printed = io.StringIO()
    try:
        with contextlib.redirect_stdout(printed):
            db = canmatrix.formats.loadp_flat(path)
    finally:
        root.removeHandler(collect)
        root.setLevel(old_level)
    problems = [f"canmatrix logged {r.levelname}: {r.getMessage()}" for r in collect.records]
    if printed.getvalue():
        problems.append(f"canmatrix printed: {printed.getvalue().strip()}")
    return db, problems


def not_available_raw(signal):
    """The raw value the DBC names "NotAvailable" for `signal`, or None."""
    raws = [int(raw) for raw, name in signal.values.items() if name == "NotAvailable"]
    return raws[0] if len(raws) == 1 else None
