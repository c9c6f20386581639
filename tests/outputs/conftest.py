import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))   # cf_check.py, output_cases.py
