import sys
from pathlib import Path

# The reference quadrature lives beside the tests and is imported as a plain module.
sys.path.insert(0, str(Path(__file__).parent))
