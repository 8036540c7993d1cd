# SPDX-License-Identifier: MIT
"""The adversary's tool: re-sign a fuzzyq record after an edit, as anyone can (FNV-1a and
XXH3 are documented in docs/FORMATS.md), so that only the checks that recompute stand.

    resign.py json FILE                 content_fnv1a of FILE (results.json, checkpoint.json,
                                        table.json) recomputed
    resign.py theta DIR VARIANT         theta_fnv1a of DIR/results.json's VARIANT from its .npy
                                        (then re-signs results.json)
    resign.py table DIR                 every array's xxh3 in DIR/table.json (then re-signs it)
"""
import json
import sys

import numpy as np
import xxhash  # Debian's python3-xxhash


def fnv1a(data: bytes) -> str:
    h = 14695981039346656037
    for b in data:
        h ^= b
        h = (h * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return f"{h:016x}"


def dump(doc) -> str:
    # nlohmann's compact dump with sorted keys: no spaces, non-ASCII kept as is.
    return json.dumps(doc, sort_keys=True, separators=(",", ":"), ensure_ascii=False)


def resign_json(path: str) -> None:
    with open(path) as f:
        doc = json.load(f)
    doc.pop("content_fnv1a", None)
    doc["content_fnv1a"] = fnv1a(dump(doc).encode())
    with open(path, "w") as f:
        json.dump(doc, f, indent=2)


def resign_theta(directory: str, variant: str) -> None:
    path = f"{directory}/results.json"
    with open(path) as f:
        doc = json.load(f)
    entry = doc["variants"][variant]
    theta = np.load(f"{directory}/{entry['theta_file']}")
    entry["theta_fnv1a"] = fnv1a(np.ascontiguousarray(theta).tobytes())
    with open(path, "w") as f:
        json.dump(doc, f, indent=2)
    resign_json(path)


def resign_table(directory: str) -> None:
    path = f"{directory}/table.json"
    with open(path) as f:
        doc = json.load(f)
    for name, file in doc["files"].items():
        data = np.ascontiguousarray(np.load(f"{directory}/{file}")).tobytes()
        doc["xxh3"][name] = xxhash.xxh3_64_hexdigest(data)
    with open(path, "w") as f:
        json.dump(doc, f, indent=2)
    resign_json(path)


if __name__ == "__main__":
    kind, *args = sys.argv[1:]
    {"json": resign_json, "theta": resign_theta, "table": resign_table}[kind](*args)
