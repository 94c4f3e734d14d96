"""``python -m trackforce``: the ``trackforce`` command (``trackforce.cli``)."""

from .cli import main

raise SystemExit(main())
