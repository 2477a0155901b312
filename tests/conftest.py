"""Test configuration: lets test modules share helpers (``from test_models_arm3 import ...``)."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
