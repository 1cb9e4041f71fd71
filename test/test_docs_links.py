"""
The README and ``docs/*.md``: every relative link reaches a file, every ``#anchor`` a heading.

Anchors are GitHub's: the heading's text in lower case, without punctuation other than ``-``
and ``_``, spaces as ``-``, and ``-1``, ``-2`` ... after repeats.  Links inside code (fenced
blocks and backticks) are text, not links.  A few milliseconds.
"""

from pathlib import Path
import re

import pytest

REPO = Path(__file__).resolve().parents[1]
DOCS = [REPO / 'README.md', *sorted((REPO / 'docs').glob('*.md'))]
README_LINES = 60  # one screen

LINK = re.compile(r'!?\[(?:[^\]\\]|\\.)*\]\(\s*<?([^)\s>]+)>?(?:\s+"[^"]*")?\s*\)')


def without_fences(text):
    """``text`` without fenced code blocks."""
    return re.sub(r'(?ms)^(```|~~~).*?^\1[^\n]*$', '', text)


def prose(text):
    """``text`` without fenced code blocks and inline code."""
    return re.sub(r'`[^`\n]*`', '', without_fences(text))


def anchors(path):
    """Return the anchors of the headings of a markdown file, as GitHub makes them."""
    seen, out = {}, set()
    for line in without_fences(path.read_text(encoding='utf-8')).splitlines():
        m = re.match(r'#{1,6}\s+(.*?)\s*#*\s*$', line)
        if not m:
            continue
        slug = re.sub(r'[^\w\- ]', '', m.group(1).strip().lower()).replace(' ', '-')
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        out.add(slug if n == 0 else f'{slug}-{n}')
    return out


def links(path):
    """``(target, anchor)`` of every relative link in ``path`` (``anchor`` '' when none)."""
    out = []
    for target in LINK.findall(prose(path.read_text(encoding='utf-8'))):
        if re.match(r'[a-zA-Z][a-zA-Z0-9+.-]*:', target):  # http:, https:, mailto:
            continue
        file, _, anchor = target.partition('#')
        out.append((path if not file else (path.parent / file).resolve(), anchor))
    return out


@pytest.mark.parametrize('doc', DOCS, ids=lambda p: str(p.relative_to(REPO)))
def test_every_relative_link_reaches_a_file_and_every_anchor_a_heading(doc):
    bad = []
    for target, anchor in links(doc):
        if not target.exists():
            bad.append(f'{target.relative_to(REPO)} does not exist')
            continue
        if anchor and (target.suffix != '.md' or anchor not in anchors(target)):
            bad.append(f'{target.relative_to(REPO)} has no heading #{anchor}')
    assert not bad, bad


def test_the_link_checker_finds_links_and_anchors_as_github_makes_them(tmp_path):
    page = tmp_path / 'page.md'
    page.write_text(
        '# Robots shipped (`urdf/`)\n\n## Reversed chains and 7-DOF arms\n'
        "## The paper's experiment\n## Speed\n## Speed\n\n"
        '[a](other.md#x) ![p](pic.png) [web](https://example.com) `[no](code.md)`\n'
        '```\n[no](block.md)\n```\n[in page](#speed-1)\n',
        encoding='utf-8',
    )
    assert anchors(page) == {
        'robots-shipped-urdf',
        'reversed-chains-and-7-dof-arms',
        'the-papers-experiment',
        'speed',
        'speed-1',
    }
    assert links(page) == [
        (tmp_path / 'other.md', 'x'),
        (tmp_path / 'pic.png', ''),
        (page, 'speed-1'),
    ]


def test_the_readme_is_one_screen():
    lines = (REPO / 'README.md').read_text(encoding='utf-8').splitlines()
    assert len(lines) <= README_LINES, f'{len(lines)} lines: move detail into docs/'
