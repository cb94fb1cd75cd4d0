"""Writes docs/network.schema.json, the JSON schema of network configuration files, from
camsync.network.config.NetworkFile.

    .venv/bin/python scripts/network_schema.py
"""

from __future__ import annotations

import json
from pathlib import Path

from camsync.network.config import schema

OUT = Path(__file__).resolve().parents[1] / "docs" / "network.schema.json"


def main() -> None:
    OUT.write_text(json.dumps(schema(), indent=2) + "\n")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
