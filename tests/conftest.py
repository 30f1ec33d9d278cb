"""Shared test configuration. Helpers live in uniquely named modules (e.g. linefiles.py),
never imported from a conftest: several conftest modules would shadow one another."""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
