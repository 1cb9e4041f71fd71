"""
Sections of bench/RESULTS.md that a benchmark script owns.

Between ``<!-- name:begin -->`` and ``<!-- name:end -->``.

bench/compare.py rewrites the file's speed tables and keeps every such
section; bench/node_latency.py and bench/robustness.py replace their own.
"""

from __future__ import annotations

import re


def markers(name):
    """Return the begin and end comments of section ``name``."""
    return f'<!-- {name}:begin -->', f'<!-- {name}:end -->'


def write_section(path, name, text):
    """
    Replace section ``name`` in ``path`` by ``text`` (which carries its markers).

    Or append it.
    """
    begin, end = markers(name)
    old = path.read_text() if path.is_file() else ''
    pattern = re.compile(re.escape(begin) + r'.*?' + re.escape(end) + r'\n?', re.S)
    new = (
        pattern.sub(lambda _: text, old)
        if pattern.search(old)
        else (old.rstrip('\n') + '\n\n' + text if old else text)
    )
    path.write_text(new)
