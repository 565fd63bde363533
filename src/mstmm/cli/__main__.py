"""``python -m mstmm.cli``."""

from . import main

main()
