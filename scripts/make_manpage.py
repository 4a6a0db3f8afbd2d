#!/usr/bin/env python3
"""Writes meltdem.1, the man page, from the command reference (docs/deck.md).

  python3 scripts/make_manpage.py docs/deck.md VERSION OUT

The page opens with the command line (its synopsis and exit codes are kept here, beside
apps/meltdem.cpp's options), then carries the deck reference section by section: headings
become .SH/.SS, code blocks no-fill blocks, table rows one indented paragraph per row, and
Markdown links their text. Standard library only (run at build time).
"""
import re
import sys

HEAD = r""".TH MELTDEM 1 "" "meltdem {version}" "User Commands"
.SH NAME
meltdem \- MPI-parallel soft-sphere DEM with heat transfer and particle melting
.SH SYNOPSIS
.nf
\fBmeltdem run\fR \fIDECK\fR [\fB\-\-out\fR \fIDIR\fR] [\fB\-\-var\fR \fINAME\fR=\fIVALUE\fR]... [\fB\-\-quiet\fR]
\fBmeltdem check\fR \fIDECK\fR [\fB\-\-var\fR \fINAME\fR=\fIVALUE\fR]...
\fBmeltdem resume\fR \fICHECKPOINT.h5\fR [\fB\-\-steps\fR \fIN\fR | \fB\-\-until\-time\fR \fIT\fR] [\fB\-\-allow\-changed\-files\fR] [\fB\-\-out\fR \fIDIR\fR] [\fB\-\-quiet\fR]
\fBmeltdem info\fR \fICHECKPOINT.h5\fR [\fB\-\-deck\fR]
\fBmeltdem help\fR [\fICOMMAND\fR]
\fBmeltdem version\fR
.fi
.SH DESCRIPTION
\fBmeltdem\fR runs an input deck: particles, walls and meshes, contact, heat transfer,
radiation, melting and a builtin liquid, on any number of MPI ranks (\fBmpirun \-np N meltdem run DECK\fR).
\fBcheck\fR carries out the set-up as \fBrun\fR would and stops before each first step.
\fBresume\fR continues a run from a checkpoint, with the deck stored in it.
\fBhelp\fR prints one deck command's reference, or the list of commands.
.SH EXIT STATUS
0 on success, 1 for an input error (the message names the deck's file:line:column and a
remedy), 2 for a runtime failure (for example a run that became unstable).
.SH DECK REFERENCE
"""


def esc(t):
    t = re.sub(r"\[([^\]]+)\]\([^)]+\)", r"\1", t)  # links: their text
    t = t.replace("\\", "\\e").replace("-", "\\-")
    t = re.sub(r"`([^`]+)`", r"\\fB\1\\fR", t)
    t = re.sub(r"\*\*([^*]+)\*\*", r"\\fB\1\\fR", t)
    t = re.sub(r"\*([^*]+)\*", r"\\fI\1\\fR", t)
    return ("\\&" + t) if t.startswith((".", "'")) else t


def main():
    src, version, out = sys.argv[1], sys.argv[2], sys.argv[3]
    lines = open(src, encoding="utf-8").read().splitlines()
    body, fence, header = [], False, None
    for line in lines[1:]:
        if line.startswith("```"):
            body.append(".fi" if fence else ".nf")
            fence = not fence
            continue
        if fence:
            body.append(esc(line.replace("`", "'")) if line else "")
            continue
        m = re.match(r"(#+) (.*)", line)
        if m:
            body.append((".SS " if len(m.group(1)) >= 3 else ".SH ") + '"' + esc(m.group(2)).replace('"', "'") + '"')
            continue
        if line.startswith("|"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            if all(re.fullmatch(r":?-+:?", c) for c in cells):
                continue
            if header is None:
                header = cells
                continue
            body.append(".TP")
            body.append(esc(cells[0]))
            body.append(esc("; ".join(f"{h}: {c}" for h, c in zip(header[1:], cells[1:]) if c)))
            continue
        header = None
        body.append(".PP" if not line.strip() else esc(line))
    with open(out, "w", encoding="utf-8") as f:
        f.write(HEAD.replace("{version}", version) + "\n".join(body) + "\n")


if __name__ == "__main__":
    main()
