import sys
from pathlib import Path

# Lets tests import the independent reference implementation beside them.
sys.path.insert(0, str(Path(__file__).parent))
