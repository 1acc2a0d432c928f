"""Shared figure conventions: headless backend, fixed metadata, PNG + PDF output."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Behaviour colours of Figure 2.5 (CR grey, HT pink, CT yellow, HR violet) and Figure 3.9.
BEHAVIOUR_COLOURS = {
    "CR": "#bdbdbd", "HT": "#f4a6c6", "CT": "#f6e27a", "HR": "#b9a3e3",
    "WH": "#f6e27a", "CD": "#bdbdbd", "CP": "#f4a6c6",
}

plt.rcParams.update(
    {
        "figure.dpi": 100,
        "savefig.dpi": 150,
        "font.size": 8,
        "axes.titlesize": 9,
        "svg.hashsalt": "hapsal",
        "pdf.fonttype": 42,
    }
)


def save(fig: plt.Figure, stem: str | Path) -> list[Path]:
    """Save ``fig`` as ``stem.png`` and ``stem.pdf`` with no date/software metadata.

    Fixed metadata makes two runs produce byte-identical files (issue: determinism).
    """
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    out = []
    for ext, meta in (
        ("png", {"Software": None}),
        ("pdf", {"Creator": None, "Producer": None, "CreationDate": None, "ModDate": None}),
    ):
        path = stem.with_name(stem.name + f".{ext}")
        tmp = path.with_name(path.name + ".tmp")
        fig.savefig(tmp, format=ext, metadata=meta)
        tmp.replace(path)
        out.append(path)
    plt.close(fig)
    return out
