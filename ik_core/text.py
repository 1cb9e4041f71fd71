"""
Outside text (frame ids, joint names) repeated in errors, logs and diagnostics.

A sender controls such text: a 1 MB ``frame_id`` would be copied into every
message that names it.  :func:`shorten` keeps the first :data:`TEXT_LIMIT`
characters, says how long the whole was, and escapes control characters (a
newline in a name would otherwise forge a log line).
"""

from __future__ import annotations

TEXT_LIMIT = 64  # characters of outside text kept where it is repeated
# characters of a whole reason (which quotes outside text shortened) kept in a log line, a status,
# a parameter refusal
REASON_LIMIT = 1000


def _escape(c):
    return c.encode('unicode_escape').decode('ascii')


def shorten(text, limit=TEXT_LIMIT):
    """``text`` printable, cut to ``limit`` characters + ``'…(N chars)'`` when longer."""
    text = str(text)
    head = text[:limit]
    if not head.isprintable():
        head = ''.join(c if c.isprintable() else _escape(c) for c in head)
    return head if len(text) <= limit else f'{head}…({len(text)} chars)'


def shorten_all(texts, limit=TEXT_LIMIT, count=8):
    """Outside strings for a message: each shortened, the first ``count``, then a total."""
    texts = list(texts)
    shown = ', '.join(repr(shorten(t, limit)) for t in texts[:count])
    return f'[{shown}]' if len(texts) <= count else f'[{shown}, …({len(texts)} in all)]'
