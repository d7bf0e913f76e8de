"""The studies' tests import the tools as the tools import each other: from studies/tools."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tools"))
