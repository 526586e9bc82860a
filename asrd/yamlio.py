"""Reading YAML as the project does everywhere: safe tags only, and no key given twice.

PyYAML keeps the last of two equal keys in a mapping without a word, so a spec that names
``seeds:`` twice silently halves its grid. Every YAML file and value asrd reads (presets, specs,
claims, run folders' ``config.yaml``, ``--set`` values) goes through ``load``, which raises
``DuplicateKeyError``, a ``yaml.MarkedYAMLError`` whose problem names the key and both lines, so
the readers' existing "not valid YAML at line N (problem)" messages show it as they show any
other YAML error.
"""

from __future__ import annotations

from typing import Any

import yaml

_BASE = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml's parser, about 10x faster, where PyYAML has it
_MERGE_TAG = "tag:yaml.org,2002:merge"


class DuplicateKeyError(yaml.MarkedYAMLError):
    """A mapping that gives one key twice."""


class UniqueKeyLoader(_BASE):  # type: ignore[misc, valid-type]
    """The safe loader, refusing a mapping whose keys repeat (merge keys ``<<`` aside)."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        first_line: dict[Any, int] = {}
        for key_node, _ in node.value:
            if key_node.tag == _MERGE_TAG:
                continue
            key = self.construct_object(key_node, deep=True)
            try:
                earlier = first_line.get(key)
            except TypeError:  # an unhashable key: the base constructor reports it
                continue
            line = key_node.start_mark.line + 1
            if earlier is not None:
                raise DuplicateKeyError(problem=f"duplicate key {key!r} (lines {earlier} and {line})",
                                        problem_mark=key_node.start_mark)
            first_line[key] = line
        return super().construct_mapping(node, deep=deep)


def load(text: str) -> Any:
    """``text`` as YAML with the safe tags; a key given twice in one mapping is a ``DuplicateKeyError``."""
    return yaml.load(text, Loader=UniqueKeyLoader)
