"""A run folder read back: summary.json, history.csv and cracks.csv as numpy structured arrays
(pandas DataFrames with .history_frame() / .cracks_frame() when pandas is installed)."""
import json
import os

import numpy as np


def _read_csv(path):
    if not os.path.exists(path) or os.path.getsize(path) == 0:
        return None
    with open(path) as f:
        header = f.readline().strip().split(",")
        if not f.readline():
            return np.zeros(0, dtype=[(h, float) for h in header])
    return np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8",
                         deletechars="")


class RunFolder:
    def __init__(self, path):
        self.path = str(path)
        if not os.path.isdir(self.path):
            raise FileNotFoundError(f"{self.path}: no such run folder")
        summary = os.path.join(self.path, "summary.json")
        self.summary = json.load(open(summary)) if os.path.exists(summary) else None
        self._history = self._cracks = None

    @property
    def finished(self):
        return self.summary is not None and self.summary.get("stop_reason") != "interrupted"

    @property
    def history(self):
        """history.csv (history.csv.partial while a run writes it) as a structured array."""
        if self._history is None:
            for name in ("history.csv", "history.csv.partial"):
                data = _read_csv(os.path.join(self.path, name))
                if data is not None:
                    self._history = data
                    break
        return self._history

    @property
    def cracks(self):
        if self._cracks is None:
            self._cracks = _read_csv(os.path.join(self.path, "cracks.csv"))
        return self._cracks

    def stages(self):
        """A staged run's stage folders, in order."""
        names = sorted((d for d in os.listdir(self.path)
                        if os.path.isdir(os.path.join(self.path, d)) and d.split("_")[0].isdigit()),
                       key=lambda d: int(d.split("_")[0]))
        return [RunFolder(os.path.join(self.path, d)) for d in names]

    def history_frame(self):
        import pandas
        return pandas.DataFrame(self.history)

    def cracks_frame(self):
        import pandas
        return pandas.DataFrame(self.cracks)

    def __repr__(self):
        return f"RunFolder({self.path!r})"


def read_run(path):
    return RunFolder(path)
