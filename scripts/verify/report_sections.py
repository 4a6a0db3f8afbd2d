"""REPORT.md as a list of sections, so that run.py rewrites only what it measured.

A section starts at a line '## title' and runs to the next one. run.py regenerates the
header, the overview and the sections of the cases it ran; every other section already in
the file (a case not run this time, or a study written by another script: hopper, drum,
scrap piece, radiation bed...) is kept where it was. New cases are appended at the end.
"""


def split(text):
    """(preamble, [(title, text)]) where preamble is everything before the first '## '."""
    preamble, sections, current = [], [], None
    for line in text.splitlines(keepends=True):
        if line.startswith("## "):
            current = [line.rstrip("\n")[3:].strip(), [line]]
            sections.append(current)
        elif current is None:
            preamble.append(line)
        else:
            current[1].append(line)
    return "".join(preamble), [(t, "".join(lines)) for t, lines in sections]


def merge(old_text, new_sections):
    """The sections of the new report, in the old file's order: each old section is replaced
    by the new one of the same title, or kept as it was; new titles are appended."""
    fresh = {}
    for s in new_sections:
        title = s.splitlines()[0][3:].strip()
        fresh[title] = s if s.endswith("\n") else s + "\n"
    _, old = split(old_text)
    out, used = [], set()
    for title, body in old:
        if title in fresh and title not in used:
            out.append(fresh[title])
            used.add(title)
        elif title not in fresh:
            out.append(body if body.endswith("\n") else body + "\n")
    out += [fresh[t] for t in fresh if t not in used]
    text = "".join(s if s.endswith("\n\n") else s + "\n" for s in out)
    return text.rstrip("\n") + "\n"
