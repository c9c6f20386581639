import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parents[1] / "transient"))   # transient_cases.py (short test wells)
