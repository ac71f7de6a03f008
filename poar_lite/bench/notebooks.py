"""How long each notebook takes to run top to bottom, and its slowest cell: the course's one table of run times.

Run: ``python -m poar_lite.bench.notebooks [--threads 1] [--out book/notebook_times.md]`` from the repository's
root. Each notebook runs in a fresh kernel, one after another, with ``OMP_NUM_THREADS`` set as asked (the README's
test command uses 1); nothing is written back to the notebooks. Run it on an idle machine: the times are wall-clock.
The README, the notebooks' headers and the instructor page quote this table.
"""
from __future__ import annotations

import argparse
import os
import platform
import time
from pathlib import Path

import nbformat


def time_notebook(path: Path, timeout: int = 1800) -> dict:
    """Execute ``path`` in a fresh kernel; its total wall seconds and its slowest code cell ``(index, seconds)``."""
    from nbclient import NotebookClient

    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(nb, timeout=timeout, kernel_name="python3",
                            resources={"metadata": {"path": str(path.parent)}})
    cells = []
    start = time.perf_counter()
    with client.setup_kernel():
        for index, cell in enumerate(nb.cells):
            if cell.cell_type != "code":
                continue
            begin = time.perf_counter()
            client.execute_cell(cell, index)
            cells.append((index, time.perf_counter() - begin))
    slowest = max(cells, key=lambda item: item[1]) if cells else (None, 0.0)
    return {"notebook": path.name, "seconds": time.perf_counter() - start, "slowest_cell": slowest}


def markdown(rows: list[dict], threads: int, load: float | None = None) -> str:
    """The table; ``load``: the machine's 1-minute load average when timing began (other jobs inflate the times)."""
    total = sum(row["seconds"] for row in rows)
    busy = "" if load is None else (f", 1-minute load average {load:.1f} when it began"
                                    + (" (other jobs were running)" if load > 0.5 else ""))
    lines = [f"Run times, `python -m poar_lite.bench.notebooks --threads {threads}` on {os.cpu_count()} cores "
             f"({platform.processor() or platform.machine()}), {time.strftime('%Y-%m-%d')}{busy}:", "",
             "| notebook | run time | slowest cell |", "|---|---|---|"]
    for row in rows:
        index, seconds = row["slowest_cell"]
        lines.append(f"| {row['notebook']} | {row['seconds']:.0f} s | cell {index}, {seconds:.0f} s |")
    lines.append(f"| all, one after another | {total / 60:.1f} min | |")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m poar_lite.bench.notebooks", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("notebooks", nargs="*", help="notebooks to time (default: notebooks/[0-9][0-9]_*.ipynb)")
    parser.add_argument("--threads", type=int, default=1, help="OMP_NUM_THREADS for the kernels")
    parser.add_argument("--out", help="also write the Markdown table to this file")
    args = parser.parse_args(argv)
    os.environ["OMP_NUM_THREADS"] = str(args.threads)  # the kernels inherit it
    paths = [Path(p) for p in args.notebooks] or sorted(Path("notebooks").glob("[0-9][0-9]_*.ipynb"))
    if not paths:
        parser.error("no notebooks found: run from the repository's root or name them")
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else None
    rows = []
    for path in paths:
        rows.append(time_notebook(path))
        print(f"{path.name}: {rows[-1]['seconds']:.0f} s", flush=True)
    table = markdown(rows, args.threads, load)
    print(table)
    if args.out:
        Path(args.out).write_text(table + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
