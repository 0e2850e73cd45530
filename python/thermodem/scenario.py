"""A scenario as a Python dict (the TOML's tables), to change keys in place before a run.

    sc = Scenario.from_file("examples/ucs_triangles.toml")
    sc["run.steps"] = 5000                  # dotted keys reach into tables
    sc["material"][0]["bond_tensile_strain"] = 2e-4
    sc["material.granite.bond_tensile_strain"] = 2e-4   # an array of tables: by name or index
    text = sc.to_toml()                     # what the run gets (and OUT/scenario.toml keeps)

Relative paths in the scenario ([specimen] path, from_checkpoint) resolve against the folder
of `origin`: the file the scenario was read from, or the one it stands for.
"""
import copy
import os
import tomllib

from . import _core


def _element(tables, part, key):
    """The table of an array of tables named `part` (its "name" key), or at index `part`."""
    for t in tables:
        if isinstance(t, dict) and t.get("name") == part:
            return t
    if part.isdigit() and int(part) < len(tables):
        return tables[int(part)]
    names = [t["name"] for t in tables if isinstance(t, dict) and "name" in t]
    raise KeyError(f"{key}: no table named '{part}' in this array of tables (names: "
                   f"{', '.join(names) or 'none'}; or an index 0..{len(tables) - 1})")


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
            if isinstance(table, list):  # an array of tables ([[material]]): by name or index
                table = _element(table, p, key)
            elif p not in table:
                if not create:
                    raise KeyError(key)
                table[p] = {}
                table = table[p]
            else:
                table = table[p]
            if not isinstance(table, (dict, list)):
                raise KeyError(f"{key}: '{p}' is not a table")
        if isinstance(table, list):
            raise KeyError(f"{key}: '{parts[-2]}' is an array of tables: name one of them "
                           f"({'.'.join(parts[:-1])}.NAME.{parts[-1]})")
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
