"""A generated section of a Markdown page, between its begin and end markers."""

from pathlib import Path


def write_section(path: str | Path, text: str, begin: str, end: str) -> None:
    """Replaces the section from `begin` to `end` (and its newline) in the page at
    `path` by `text`, which holds both markers; appends it where the page has none."""
    p = Path(path)
    doc = p.read_text()
    if begin in doc and end in doc:
        doc = doc[: doc.index(begin)] + text + doc[doc.index(end) + len(end) + 1 :]
    else:
        doc = doc.rstrip("\n") + "\n\n" + text
    p.write_text(doc)
