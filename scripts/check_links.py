#!/usr/bin/env python3
"""Checks that every relative link in README.md and docs/**/*.md resolves.

A link resolves when its file or folder exists inside the repository (a user's clone has
nothing beside it) and, for a `FILE.md#anchor` or `#anchor` link, when the anchor is the
GitHub slug of a heading of that file. http(s) and mailto links are not checked.

Usage: python3 scripts/check_links.py [REPO_ROOT]   (default: the folder above scripts/)
Prints `FILE:LINE: broken link TARGET` for each broken link and exits 1; else one line
with the count, and exits 0.
"""

import re
import sys
import unicodedata
from pathlib import Path
from urllib.parse import unquote

EXTERNAL = ("http://", "https://", "mailto:")

# [text](target) and ![alt](target); a target may hold one level of parentheses and be
# followed by a title: (path "title")
INLINE_LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\[\]]*\])*\]\(\s*(<[^>]*>|(?:[^()\s]|\([^()\s]*\))*)(?:\s+[\"'(][^)]*)?\s*\)")
# [id]: target (a reference definition, at the start of a line)
REFERENCE_DEFINITION = re.compile(r"^ {0,3}\[[^\]]+\]:\s*(<[^>]*>|\S+)")
# <a href="..."> and <img src="..."> written as HTML
HTML_LINK = re.compile(r"<(?:a|img)\b[^>]*?\b(?:href|src)\s*=\s*[\"']([^\"']*)[\"']", re.IGNORECASE)
# anchors written as HTML: <a name="x"> or id="x"
HTML_ANCHOR = re.compile(r"<[a-z][^>]*?\b(?:name|id)\s*=\s*[\"']([^\"']+)[\"']", re.IGNORECASE)
FENCE = re.compile(r"^ {0,3}(`{3,}|~{3,})")
ATX_HEADING = re.compile(r"^ {0,3}(#{1,6})(?:[ \t]+(.*?))?(?:[ \t]+#+)?[ \t]*$")
SETEXT_UNDERLINE = re.compile(r"^ {0,3}(=+|-+)[ \t]*$")
INLINE_CODE = re.compile(r"(`+)(.+?)\1")


def prose_lines(text):
    """(line number, line) of the lines outside fenced code blocks."""
    fence = None
    for number, line in enumerate(text.splitlines(), start=1):
        m = FENCE.match(line)
        if fence is None:
            if m:
                fence = m.group(1)[0] * len(m.group(1))
                continue
            yield number, line
        elif m and m.group(1).startswith(fence) and line.strip() == m.group(1):
            fence = None


def slug(heading):
    """GitHub's anchor for a heading: the rendered text, lower case, without punctuation
    (letters, digits, marks, '_', '-' and spaces stay), spaces as '-'."""
    text = INLINE_CODE.sub(lambda m: m.group(2), heading)
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", text)  # a link's text
    text = re.sub(r"<[^>]+>", "", text)  # HTML tags
    text = re.sub(r"(\*+|(?<!\w)_+|_+(?!\w))", "", text)  # emphasis, not snake_case
    kept = []
    for ch in text.strip().lower():
        if ch in " -_" or unicodedata.category(ch)[0] in "LNM":
            kept.append(ch)
    return "".join(kept).replace(" ", "-")


_anchors = {}


def anchors(path):
    """Every anchor of a Markdown file: its headings' slugs (repeats as slug-1, slug-2, ...)
    and the HTML names and ids written in it."""
    if path in _anchors:
        return _anchors[path]
    found, seen = set(), {}
    previous = None
    for _, line in prose_lines(path.read_text(encoding="utf-8")):
        heading = None
        m = ATX_HEADING.match(line)
        if m:
            heading = m.group(2) or ""
        elif previous and SETEXT_UNDERLINE.match(line):
            heading = previous.strip()
        if heading is not None:
            base = slug(heading)
            n = seen.get(base, 0)
            seen[base] = n + 1
            found.add(base if n == 0 else f"{base}-{n}")
        found.update(HTML_ANCHOR.findall(line))
        # a setext heading's text: a paragraph line (not a table row, a list item or a heading)
        plain = line.strip() and not m and heading is None and not re.match(r"^\s*([|>*+-]|\d+[.)])\s", line + " ")
        previous = line if plain else None
    _anchors[path] = found
    return found


def link_targets(line):
    """The link targets of one line of prose (inline code left out)."""
    line = INLINE_CODE.sub(lambda m: " " * len(m.group(0)), line)
    targets = [m.group(1) for m in INLINE_LINK.finditer(line)]
    m = REFERENCE_DEFINITION.match(line)
    if m:
        targets.append(m.group(1))
    targets += HTML_LINK.findall(line)
    return [t[1:-1] if t.startswith("<") and t.endswith(">") else t for t in targets]


def broken(target, source, root):
    """Why `target`, linked from `source`, does not resolve (for a reader of this code);
    None when it does."""
    path_part, _, anchor = target.partition("#")
    path_part = unquote(path_part)
    if path_part.startswith("/"):
        return "an absolute path"
    resolved = (source.parent / path_part).resolve() if path_part else source
    try:
        resolved.relative_to(root)
    except ValueError:
        return "outside the repository"
    if not resolved.exists():
        return "no such file"
    if anchor and resolved.suffix.lower() == ".md" and resolved.is_file():
        if unquote(anchor).lower() not in {a.lower() for a in anchors(resolved)}:
            return "no such heading"
    return None


def markdown_files(root):
    files = [root / "README.md"] if (root / "README.md").is_file() else []
    docs = root / "docs"
    if docs.is_dir():
        files += sorted(p for p in docs.rglob("*.md") if p.is_file())
    return files


def main(argv):
    root = Path(argv[1] if len(argv) > 1 else Path(__file__).resolve().parent.parent).resolve()
    files = markdown_files(root)
    checked, failures = 0, []
    for source in files:
        for number, line in prose_lines(source.read_text(encoding="utf-8")):
            for target in link_targets(line):
                if not target or target.lower().startswith(EXTERNAL):
                    continue
                checked += 1
                why = broken(target, source, root)
                if why:
                    failures.append(f"{source.relative_to(root)}:{number}: broken link {target}")
    for f in failures:
        print(f)
    if failures:
        print(f"check_links: {len(failures)} of {checked} relative links in {len(files)} files are broken",
              file=sys.stderr)
        return 1
    print(f"check_links: all {checked} relative links in {len(files)} files resolve")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
