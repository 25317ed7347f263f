"""The run's loss log: ``losses.jsonl`` (one object per logged step), ``losses.csv`` and ``loss_curve.png``.

JSONL rows: {"step", "phase", "lr", "split": "train"|"val", "time_s", <loss name>: float, ...}. The CSV is
rewritten from the JSONL (columns: the union of keys, in first-seen order) whenever the curve is drawn, so it
is always complete and atomically replaced. On resume the rows after the resumed step are dropped, so the log
of a resumed run equals that of an uninterrupted one (up to time_s).
"""
from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

from animallift.train._io import atomic_write_bytes, atomic_write_text

_META = ("step", "phase", "split", "lr", "time_s")


class LossLog:
    def __init__(self, run_dir: str | Path):
        self.dir = Path(run_dir)
        self.jsonl = self.dir / "losses.jsonl"
        self.csv = self.dir / "losses.csv"
        self.png = self.dir / "loss_curve.png"
        self.rows: list[dict] = []
        if self.jsonl.is_file():
            for line in self.jsonl.read_text(encoding="utf-8").splitlines():
                if line.strip():
                    try:
                        self.rows.append(json.loads(line))
                    except json.JSONDecodeError:  # a torn last line of a killed run
                        break

    def truncate(self, step: int) -> None:
        """Keep rows with step < ``step`` (the steps a resumed run will redo are logged again)."""
        self.rows = [r for r in self.rows if int(r["step"]) < step]
        atomic_write_text(self.jsonl, "".join(json.dumps(r, sort_keys=True) + "\n" for r in self.rows))

    def append(self, row: dict) -> None:
        row = {k: (float(v) if hasattr(v, "__float__") and not isinstance(v, (str, bool, int)) else v)
               for k, v in row.items()}
        self.rows.append(row)
        with open(self.jsonl, "a", encoding="utf-8") as fh:
            fh.write(json.dumps(row, sort_keys=True) + "\n")

    def write_csv(self) -> None:
        columns: list[str] = []
        for r in self.rows:
            for k in r:
                if k not in columns:
                    columns.append(k)
        columns = [c for c in _META if c in columns] + [c for c in columns if c not in _META]
        buf = io.StringIO()
        writer = csv.DictWriter(buf, fieldnames=columns, restval="", lineterminator="\n")
        writer.writeheader()
        writer.writerows(self.rows)
        atomic_write_text(self.csv, buf.getvalue())

    def loss_names(self) -> list[str]:
        names: list[str] = []
        for r in self.rows:
            for k, v in r.items():
                if k not in _META and isinstance(v, (int, float)) and k not in names:
                    names.append(k)
        return names

    def plot(self) -> None:
        """One panel per loss (log y), train as a line, val as dots; the phase switch as a dashed line."""
        self.write_csv()
        names = self.loss_names()
        if not names:
            return
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.ticker import FormatStrFormatter, NullFormatter

        cols = min(4, len(names))
        rows = math.ceil(len(names) / cols)
        fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.4 * rows), squeeze=False)
        ae_steps = [r["step"] for r in self.rows if r.get("phase") == "ae"]
        switch = max(ae_steps) if ae_steps and any(r.get("phase") == "joint" for r in self.rows) else None
        for ax, name in zip(axes.flat, names):
            for split, style in (("train", "-"), ("val", "o")):
                pts = [(r["step"], r[name]) for r in self.rows
                       if r.get("split", "train") == split and isinstance(r.get(name), (int, float))
                       and math.isfinite(r[name])]
                if pts:
                    xs, ys = zip(*pts)
                    ax.plot(xs, ys, style, ms=3, lw=1, label=split)
            values = [r[name] for r in self.rows if isinstance(r.get(name), (int, float))]
            if values and all(v > 0 for v in values):
                ax.set_yscale("log")
                # plain labels: log axes default to mathtext labels, which cost ~1 s per figure to lay out
                ax.yaxis.set_major_formatter(FormatStrFormatter("%.3g"))
                ax.yaxis.set_minor_formatter(NullFormatter())
            if switch is not None:
                ax.axvline(switch, color="grey", ls="--", lw=0.8)
            ax.set_title(name, fontsize=9)
            ax.tick_params(labelsize=7)
        for ax in list(axes.flat)[len(names):]:
            ax.axis("off")
        axes.flat[0].legend(fontsize=7)
        fig.subplots_adjust(left=0.07, right=0.98, bottom=0.06, top=0.94, wspace=0.35, hspace=0.45)
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=90)
        plt.close(fig)
        atomic_write_bytes(self.png, buf.getvalue())
