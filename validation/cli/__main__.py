"""`python -m validation.cli ...`: the same as `ccatmd ...`."""
import sys

from .program import main

sys.exit(main())
