"""The table of paper-stated numbers against measured values (Markdown and CSV) and the run log."""

import csv
import datetime
import os
import platform


COLUMNS = ("figure", "quantity", "paper", "vibrosweep", "verdict", "how it was measured", "file")


def _md_cell(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def table_markdown(rows):
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    for r in rows:
        cells = (r.figure, r.quantity, r.paper, r.measured, r.verdict, r.method, r.source)
        lines.append("| " + " | ".join(_md_cell(c) for c in cells) + " |")
    return "\n".join(lines) + "\n"


BEGIN, END = "<!-- table:begin (tools/reproduce-paper) -->", "<!-- table:end -->"


def _wall(timings, plan):
    reused = sum(1 for j in plan if j.reused)
    text = f"wall time {timings['wall']:.0f} s"
    if reused:
        text += f"; {reused} of {len(plan)} runs reused from identical earlier runs"
    return text


def update_doc(doc, rows, quick, timings, stamp, plan):
    """Replaces the block between the table markers of docs/paper-reproduction.md (if present)."""
    if not os.path.exists(doc):
        return False
    with open(doc) as f:
        text = f.read()
    if BEGIN not in text or END not in text:
        return False
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    counts = {}
    for r in rows:
        counts[r.verdict] = counts.get(r.verdict, 0) + 1
    summary = ", ".join(f"{v} {k}" for k, v in sorted(counts.items(), key=lambda kv: -kv[1]))
    block = (f"{BEGIN}\n_Written by `tools/reproduce-paper{' --quick' if quick else ''}` on {stamp} "
             f"({_wall(timings, plan)}); {len(rows)} numbers: {summary}._\n\n"
             + table_markdown(rows) + END)
    with open(doc + ".partial", "w") as f:
        f.write(head + block + tail)
    os.replace(doc + ".partial", doc)
    return True


def write(out, rows, pictures, plan, quick, binary, timings, log_lines, doc=None):
    counts = {}
    for r in rows:
        counts[r.verdict] = counts.get(r.verdict, 0) + 1
    summary = ", ".join(f"{v} {k}" for k, v in sorted(counts.items(), key=lambda kv: -kv[1]))
    stamp = datetime.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    head = (f"<!-- written by tools/reproduce-paper{' --quick' if quick else ''} on {stamp}; "
            "do not edit by hand -->\n\n")
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write(head)
        f.write(f"{len(rows)} numbers: {summary}.\n\n")
        f.write(table_markdown(rows))
    with open(os.path.join(out, "table.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS + ("paper_value", "value"))
        for r in rows:
            w.writerow((r.figure, r.quantity, r.paper, r.measured, r.verdict, r.method, r.source,
                        "" if r.paper_value != r.paper_value else f"{r.paper_value:.10g}",
                        "" if r.value != r.value else f"{r.value:.10g}"))
    if doc:
        update_doc(doc, rows, quick, timings, stamp, plan)
    with open(os.path.join(out, "run-log.md"), "w") as f:
        f.write(head)
        f.write(f"# reproduce-paper run ({'quick' if quick else 'full'} grids)\n\n")
        f.write(f"- host: {platform.node() or '?'} ({os.cpu_count()} CPUs), binary `{binary}`\n")
        f.write(f"- {_wall(timings, plan)}: runs {timings['runs']:.0f} s, measurements "
                f"{timings['measure']:.0f} s, figures {timings['figures']:.0f} s\n\n")
        f.write("| run | seconds | command |\n|---|---|---|\n")
        for job in plan:
            cmd = " ".join([job.command, *job.args])
            f.write(f"| {job.name} | {'reused' if job.reused else f'{job.seconds:.1f}'} | "
                    f"`{_md_cell(cmd)}` |\n")
        f.write("\n```\n" + "\n".join(log_lines) + "\n```\n")
