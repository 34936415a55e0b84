# SPDX-License-Identifier: Apache-2.0
"""Duet recordings (MCAP) as numpy arrays, decoded by the project's own reader (`duet bag export`'s messages)."""
import json

import numpy as np

from . import _duet

_DQ = ("w", "x", "y", "z", "dw", "dx", "dy", "dz")


class Topic:
    """The samples of one topic: `log_time`, `publish_time`, `sequence` (int64 ns / counters, (N,)),
    `messages` (the decoded samples as dicts) and field access by dotted path: `t["pose"]` (N × 8 for a dual
    quaternion), `t["header.stamp_ns"]` (N,), `t["q"]` (N × n when every sample has n values, else a list)."""

    def __init__(self, name, type_name):
        self.name, self.type = name, type_name
        self.messages, self._log, self._pub, self._seq = [], [], [], []

    def _add(self, line):
        self._log.append(line["log_time"])
        self._pub.append(line["publish_time"])
        self._seq.append(line["sequence"])
        self.messages.append(line["message"])

    def _finish(self):
        self.log_time = np.array(self._log, dtype=np.int64)
        self.publish_time = np.array(self._pub, dtype=np.int64)
        self.sequence = np.array(self._seq, dtype=np.int64)
        del self._log, self._pub, self._seq

    def __len__(self):
        return len(self.messages)

    def __getitem__(self, path):
        values = []
        for m in self.messages:
            v = m
            for k in path.split("."):
                v = v[k]
            values.append(v)
        if values and isinstance(values[0], dict) and all(k in values[0] for k in _DQ):
            return np.array([[v[k] for k in _DQ] for v in values], dtype=float).reshape(len(values), 8)
        if values and isinstance(values[0], list):
            if all(len(v) == len(values[0]) for v in values) and all(isinstance(x, (int, float)) for v in values for x in v):
                return np.array(values, dtype=float).reshape(len(values), len(values[0]))
            return [np.array(v) for v in values]
        if values and isinstance(values[0], (int, float)) and not isinstance(values[0], bool):
            return np.array(values)
        return values

    def __repr__(self):
        return f"Topic('{self.name}', {self.type}, {len(self)} samples)"


def read_bag(path, topics=()):
    """Reads a Duet MCAP recording: a dict topic name → Topic (all topics, or those named)."""
    text = _duet._export_jsonl(str(path), list(topics))
    out = {}
    for line in text.splitlines():
        j = json.loads(line)
        t = out.get(j["topic"])
        if t is None:
            t = out[j["topic"]] = Topic(j["topic"], j["type"])
        t._add(j)
    for t in out.values():
        t._finish()
    return out
