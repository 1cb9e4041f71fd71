"""
Docs and comments state what is true now: the history grep of the repository's hook finds nothing.

History (how a bug was found, an issue number, what a number was in an earlier run) belongs in
commit messages.  The pattern is the before-stop hook's, over the same places.
"""

from pathlib import Path
import re

REPO = Path(__file__).resolve().parents[1]
HISTORY = re.compile(
    r'[Ii]ssue [0-9]+'
    r'|\b(used to|until [a-z]+ (became|was)|the run before|this evening|last night)\b'
)
PLACES = ('docs', 'ik_core', 'ik_node', 'README.md')


def _files():
    for place in PLACES:
        path = REPO / place
        if path.is_file():
            yield path
        else:
            yield from (p for p in sorted(path.rglob('*')) if p.is_file() and p.suffix != '.png')


def test_docs_and_comments_narrate_no_history():
    found = []
    for path in _files():
        try:
            text = path.read_text(encoding='utf-8')
        except UnicodeDecodeError:
            continue
        for number, line in enumerate(text.splitlines(), 1):
            if HISTORY.search(line):
                found.append(f'{path.relative_to(REPO)}:{number}: {line.strip()}')
    assert not found, '\n'.join(found)
