"""A scenario as a Python dict (the TOML's tables), to change keys in place before a run.

    sc = Scenario.from_file("examples/ucs_triangles.toml")
    sc["run.steps"] = 5000                  # dotted keys reach into tables
    sc["material"][0]["bond_tensile_strain"] = 2e-4
    text = sc.to_toml()                     # what the run gets (and OUT/scenario.toml keeps)

Relative paths in the scenario ([specimen] path, from_checkpoint) resolve against the folder
of `origin`: the file the scenario was read from, or the one it stands for.
"""
import copy
import os
import tomllib

from . import _core


class Scenario:
    def __init__(self, data, origin="scenario.toml"):
        self.data = data
        self.origin = os.path.abspath(str(origin))

    @classmethod
    def from_file(cls, path):
        with open(path, "rb") as f:
            return cls(tomllib.load(f), path)

    @classmethod
    def from_toml(cls, text, origin="scenario.toml"):
        return cls(tomllib.loads(text), origin)

    @classmethod
    def from_dict(cls, data, origin="scenario.toml"):
        return cls(copy.deepcopy(data), origin)

    def copy(self):
        return Scenario(copy.deepcopy(self.data), self.origin)

    def to_toml(self):
        """The scenario as TOML text (the run reads it as it would the file)."""
        return _core.dict_to_toml(self.data)

    def _parent(self, key, create):
        parts = key.split(".")
        table = self.data
        for p in parts[:-1]:
            if p not in table:
                if not create:
                    raise KeyError(key)
                table[p] = {}
            table = table[p]
            if not isinstance(table, dict):
                raise KeyError(f"{key}: '{p}' is not a table")
        return table, parts[-1]

    def __getitem__(self, key):
        table, last = self._parent(key, False)
        return table[last]

    def __setitem__(self, key, value):
        table, last = self._parent(key, True)
        table[last] = value

    def __delitem__(self, key):
        table, last = self._parent(key, False)
        del table[last]

    def __contains__(self, key):
        try:
            self[key]
            return True
        except KeyError:
            return False

    def __repr__(self):
        return f"Scenario({sorted(self.data)}, origin={self.origin!r})"
