"""Writing Matplotlib figures as PNG files, shared by the figure modules."""

from __future__ import annotations

from pathlib import Path


class PngWriter:
    """Saves figures as ``out_dir/NAME`` (the folder is created) at 110 dpi, closes them, and
    keeps the paths written, in order, in ``written``."""

    def __init__(self, out_dir: Path):
        self.out_dir = Path(out_dir)
        self.out_dir.mkdir(parents=True, exist_ok=True)
        self.written: list[Path] = []

    def save(self, fig, name: str) -> Path:
        import matplotlib.pyplot as plt

        path = self.out_dir / name
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)
        self.written.append(path)
        return path
