"""``python -m trackforce.cli``: the ``trackforce`` command."""

from trackforce.cli import main

raise SystemExit(main())
