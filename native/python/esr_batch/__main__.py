"""python -m esr_batch: see esr_batch/__init__.py."""
import sys

from esr_batch.cli import main

sys.exit(main())
